#include "yaml_input.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace tentacles::io::detail {
namespace {

// yaml-cpp builds its nodes with the first of two equal keys winning and no word about the second; its
// parser's events show every key where the file has it, so one pass over them finds duplicates (aliases are
// not followed, so the pass is linear in the text however the anchors nest).
class KeyChecker : public YAML::EventHandler {
 public:
  explicit KeyChecker(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    remember(anchor, std::string(kNullKey));
    leaf(mark, std::string(kNullKey));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto found = anchors_.find(anchor);
    if (found == anchors_.end() || !found->second)
      leaf(mark, std::nullopt);
    else
      leaf(mark, *found->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    remember(anchor, value);
    leaf(mark, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    remember(anchor, std::nullopt);
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    remember(anchor, std::nullopt);
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  // Stands for a null key (~, null or nothing) in the key sets: text that no scalar key can hold.
  static constexpr std::string_view kNullKey{"\0null", 5};

  struct Collection {
    bool is_map = false;
    std::string path;  // "" for the document itself
    bool expecting_key = true;
    std::string key;  // the key whose value comes next
    std::unordered_map<std::string, YAML::Mark> keys;
    std::size_t index = 0;  // of the next item in a list
  };

  static std::string shown(const std::string& key) { return key == kNullKey ? "null" : key; }

  void remember(YAML::anchor_t anchor, std::optional<std::string> scalar) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = std::move(scalar);
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::runtime_error(
        fmt::format("{}: {}: {}", file_, path.empty() ? "top level" : shown_text(path), what));
  }

  // The path of the node that starts now, as the readers name keys: planner.speed_set, map.shapes[0].
  std::string child_path() const {
    const Collection& parent = stack_.back();
    if (!parent.is_map) return fmt::format("{}[{}]", parent.path, parent.index);
    const std::string key = shown(parent.key);
    return parent.path.empty() ? key : parent.path + "." + key;
  }

  // A scalar, a null or an alias: a key when its mapping expects one (`text` nullopt when it is not plain
  // text), else a value.
  void leaf(const YAML::Mark& mark, const std::optional<std::string>& text) {
    if (stack_.empty()) return;
    Collection& top = stack_.back();
    if (top.is_map && top.expecting_key) {
      if (!text) not_plain_text(mark);
      const auto [entry, inserted] = top.keys.emplace(*text, mark);
      if (!inserted) {
        top.key = *text;
        fail(child_path(),
             fmt::format("duplicate key at line {}, column {} (first at line {}, column {})", mark.line + 1,
                         mark.column + 1, entry->second.line + 1, entry->second.column + 1));
      }
      top.key = *text;
      top.expecting_key = false;
      return;
    }
    value_done();
  }

  [[noreturn]] void not_plain_text(const YAML::Mark& mark) const {
    fail(stack_.back().path, fmt::format("the key at line {}, column {} must be plain text, not a list or a "
                                         "mapping",
                                         mark.line + 1, mark.column + 1));
  }

  void open(const YAML::Mark& mark, bool is_map) {
    Collection next;
    next.is_map = is_map;
    if (!stack_.empty()) {
      if (stack_.back().is_map && stack_.back().expecting_key) not_plain_text(mark);
      next.path = child_path();
    }
    stack_.push_back(std::move(next));
  }

  void close() {
    stack_.pop_back();
    value_done();
  }

  // The value of a mapping's key, or an item of a list, is complete.
  void value_done() {
    if (stack_.empty()) return;
    Collection& top = stack_.back();
    if (top.is_map)
      top.expecting_key = true;
    else
      ++top.index;
  }

  const std::string& file_;
  std::vector<Collection> stack_;
  std::unordered_map<YAML::anchor_t, std::optional<std::string>> anchors_;  // scalar text, or nullopt
};

constexpr std::size_t kShownCharacters = 100;

void render(const YAML::Node& node, std::string& out) {
  if (out.size() > kShownCharacters) return;
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      out += "null";
      return;
    case YAML::NodeType::Scalar:
      out += node.Scalar().empty() ? "''" : node.Scalar();
      return;
    case YAML::NodeType::Sequence: {
      out += '[';
      bool first = true;
      for (const auto& item : node) {
        if (out.size() > kShownCharacters) break;
        if (!first) out += ", ";
        first = false;
        render(item, out);
      }
      out += ']';
      return;
    }
    case YAML::NodeType::Map: {
      out += '{';
      bool first = true;
      for (const auto& entry : node) {
        if (out.size() > kShownCharacters) break;
        if (!first) out += ", ";
        first = false;
        render(entry.first, out);
        out += ": ";
        render(entry.second, out);
      }
      out += '}';
      return;
    }
  }
}

}  // namespace

YAML::Node parse_yaml(std::string_view text, const std::string& file) {
  const std::string copy(text);
  YAML::Node root;
  try {
    root = YAML::Load(copy);
    std::istringstream in(copy);
    YAML::Parser parser(in);
    KeyChecker checker(file);
    parser.HandleNextDocument(checker);
    if (parser.HandleNextDocument(checker))
      throw std::runtime_error(file + ": top level: holds more than one YAML document (---)");
  } catch (const YAML::ParserException& error) {
    throw YamlSyntaxError(error.mark.line + 1, error.mark.column + 1, error.msg);
  } catch (const YAML::Exception& error) {
    throw YamlSyntaxError(error.mark.line + 1, error.mark.column + 1, error.msg);
  }
  return root;
}

std::string yaml_text(const YAML::Node& node) {
  std::string out;
  render(node, out);
  return shown_text(out);
}

std::string shown_text(std::string_view text) {
  std::size_t end = text.size();
  if (end > kShownCharacters) {
    end = kShownCharacters;
    // Cut between UTF-8 characters, not inside one.
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  }
  std::string out;
  for (const char c : text.substr(0, end)) {
    if (c == '\0')
      out += "\\0";
    else
      out += c;
  }
  return end < text.size() ? out + "..." : out;
}

std::optional<WholeNumber> parse_whole_number(std::string_view text) {
  WholeNumber number;
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    number.negative = text.front() == '-';
    text.remove_prefix(1);
  }
  if (text.empty() || (text.size() > 1 && text.front() == '0')) return std::nullopt;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (number.beyond_64_bits || number.magnitude > (kMax - digit) / 10) {
      number.beyond_64_bits = true;
      number.magnitude = kMax;
    } else {
      number.magnitude = number.magnitude * 10 + digit;
    }
  }
  return number;
}

}  // namespace tentacles::io::detail
