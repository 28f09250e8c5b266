#include "problems/kinematics.h"

#include <ceres/jet.h>

#include "problems/internal/kinematics_impl.h"

namespace softdob {

using Jet1 = ceres::Jet<double, 1>;

template void CalcKinematics<double, double>(const Model&, const VectorX<double>&,
                                             Kinematics*);
template Vector3<double> CalcBodyPoint<double, double>(const Model&, const VectorX<double>&,
                                                       const Kinematics&, int, const double&,
                                                       Matrix3X<double>*, Matrix3X<double>*,
                                                       Matrix3<double>*);
template Eigen::Matrix<double, 2, 2> CalcBendingRateMap<double>(const SegmentPose<double>&);
template void CalcKinematics<Jet1, double>(const Model&, const VectorX<Jet1>&,
                                           KinematicsTpl<Jet1>*);
template Vector3<Jet1> CalcBodyPoint<Jet1, double>(const Model&, const VectorX<Jet1>&,
                                                   const KinematicsTpl<Jet1>&, int, const Jet1&,
                                                   Matrix3X<Jet1>*, Matrix3X<Jet1>*,
                                                   Matrix3<Jet1>*);

}  // namespace softdob
