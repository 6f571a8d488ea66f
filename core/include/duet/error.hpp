#pragma once
// Set-up errors. Everything a user gives duet (files, scenario keys, overrides) is checked when it
// is read; a problem throws InputError with the place (file, line, column, key) and what was
// expected. The command maps InputError to exit code 2. Inside the control cycle nothing throws:
// functions return a status instead.

#include <stdexcept>
#include <string>

namespace duet {

class InputError : public std::runtime_error {
 public:
  // `where` is e.g. "scenarios/e1.yaml:12:5" or "models/robot.urdf"; `key` may be empty.
  InputError(std::string where, std::string key, const std::string& what)
      : std::runtime_error(format(where, key, what)), where_(std::move(where)), key_(std::move(key)) {}
  explicit InputError(const std::string& what) : std::runtime_error(what) {}

  const std::string& where() const { return where_; }
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& where, const std::string& key, const std::string& what) {
    std::string s = where;
    if (!key.empty()) s += (s.empty() ? "" : ": ") + std::string("key '") + key + "'";
    if (!s.empty()) s += ": ";
    return s + what;
  }
  std::string where_;
  std::string key_;
};

// A failure at run time that is not the user's input: physics diverged, I/O failed. Exit code 3.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace duet
