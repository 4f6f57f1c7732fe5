#include "cli_common.hpp"

#include <cmath>

namespace tentacles::cli {

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "value = \"" + text + "\": must be a number";
        }
        if (used != text.size()) return "value = \"" + text + "\": must be a number";
        if (!std::isfinite(value)) return "value = " + text + ": must be a finite number";
        return {};
      },
      "FINITE");
}

std::string resolve_format(const std::optional<std::string>& format, const std::string& output,
                           const std::string& fallback) {
  if (format) return *format;
  const std::string extension = std::filesystem::path(output).extension().string();
  for (const char* known : {"json", "csv", "svg", "png"})
    if (extension == std::string(".") + known) return known;
  return fallback;
}

}  // namespace tentacles::cli
