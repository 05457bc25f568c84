#pragma once
// Error types shared by every module. User-facing errors name the file and the field (or offset)
// they are about, so the CLI can print one clear line and exit non-zero.
#include <stdexcept>
#include <string>

namespace moire {

// Bad input from the user: a scene file, a glTF, an image, a CLI flag, a setting the device lacks.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, const std::string& message)
      : std::runtime_error(format(file, field, message)),
        file_(std::move(file)),
        field_(std::move(field)) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  static std::string format(const std::string& file, const std::string& field,
                            const std::string& message) {
    std::string out;
    if (!file.empty()) out += file + ": ";
    if (!field.empty()) out += field + ": ";
    return out + message;
  }
  std::string file_, field_;
};

// The device or driver could not do what was asked (no Vulkan device, an unsupported feature,
// a VkResult error, a shader that failed to compile).
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace moire
