#ifndef SOFTDOB_PROBLEMS_ERRORS_H_
#define SOFTDOB_PROBLEMS_ERRORS_H_

#include <stdexcept>
#include <string>

namespace softdob {

// Thrown for bad user input: files, command-line values, model parameters.
// what() reads "FILE:LINE: FIELD: MESSAGE" (LINE omitted when 0, FIELD when empty),
// so that a user can go straight to the offending cell. Programmer errors are CHECKs.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& field,
             const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_ERRORS_H_
