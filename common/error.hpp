#pragma once
// Errors raised at file and API boundaries. The CLI turns an InputError into one line on stderr and
// exit code 2; numerical failures are not exceptions but reported results (see sim/ and iqc/).
#include <stdexcept>
#include <string>

namespace hale {

// Bad input: names the file, the key path (and line where known), the value found and what was
// expected, so the user can fix the file without reading code.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string value, std::string expected,
             int line = -1);
  // Free-form message for errors that have no key (unreadable file, inconsistent dimensions).
  explicit InputError(const std::string& message);
  // The same for a variable of a binary file (a .mat file's `nw`): "file: variable 'nw': got
  // ..."; key() is the variable's name.
  [[nodiscard]] static InputError in_variable(std::string file, std::string variable,
                                              std::string value, std::string expected);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  InputError(std::string file, std::string key, std::string value, std::string expected, int line,
             const char* noun);
  std::string file_;
  std::string key_;
};

// A violated internal invariant: a bug, never the user's fault.
class LogicError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Always-on check with an explanatory message (like DRAKE_DEMAND); for hot loops use assert().
#define HALE_DEMAND(condition, message)                                             \
  do {                                                                              \
    if (!(condition))                                                               \
      throw ::hale::LogicError(std::string("internal check failed: ") + (message)); \
  } while (false)

}  // namespace hale
