#ifndef MRSLAM_COMMON_STATUS_STATUS_H_
#define MRSLAM_COMMON_STATUS_STATUS_H_

#include <optional>
#include <string>
#include <utility>

namespace mrslam {

// The result of an operation that can fail for expected reasons (bad file, bad config,
// singular geometry): ok, or a message a user can act on.
class Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

}  // namespace mrslam

#endif  // MRSLAM_COMMON_STATUS_STATUS_H_
