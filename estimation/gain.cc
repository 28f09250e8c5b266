#include "estimation/gain.h"

namespace softdob {

// The only translation unit that compiles the Jet code of the built-in gains.
template class AutoDiffGain<ConstantGain>;
template class AutoDiffGain<DesensitizedGain>;

}  // namespace softdob
