#include "problems/errors.h"

#include <sstream>

namespace softdob {
namespace {

std::string Format(const std::string& file, int line, const std::string& field,
                   const std::string& message) {
  std::ostringstream out;
  if (!file.empty()) {
    out << file;
    if (line > 0) out << ":" << line;
    out << ": ";
  }
  if (!field.empty()) out << field << ": ";
  out << message;
  return out.str();
}

}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& field,
                       const std::string& message)
    : std::runtime_error(Format(file, line, field, message)),
      file_(file),
      line_(line),
      field_(field) {}

}  // namespace softdob
