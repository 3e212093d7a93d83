#pragma once
// A small, strict XML reader for the XDMF tests: elements, attributes, text,
// the XML declaration, a DOCTYPE, comments and the five predefined entities.
// It throws on anything that is not well-formed (unclosed or mismatched tags,
// duplicate attributes, stray characters after the root), which is what the
// test needs; it is not a general XML parser (no CDATA, no DTD processing).

#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gouge::output::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  // character data directly inside, entities decoded

  // The children called `child_name`.
  std::vector<const XmlElement*> all(std::string_view child_name) const {
    std::vector<const XmlElement*> found;
    for (const auto& child : children) {
      if (child->name == child_name) found.push_back(child.get());
    }
    return found;
  }
  // The one child called `child_name`; throws unless there is exactly one.
  const XmlElement& one(std::string_view child_name) const {
    const std::vector<const XmlElement*> found = all(child_name);
    if (found.size() != 1) {
      throw std::runtime_error("<" + name + "> has " + std::to_string(found.size()) + " <" +
                               std::string(child_name) + "> children, expected one");
    }
    return *found.front();
  }
  const std::string& attribute(const std::string& key) const {
    const auto found = attributes.find(key);
    if (found == attributes.end()) {
      throw std::runtime_error("<" + name + "> has no attribute " + key);
    }
    return found->second;
  }
};

class XmlReader {
 public:
  static std::unique_ptr<XmlElement> parse(std::string_view text) {
    XmlReader reader(text);
    return reader.document();
  }

 private:
  explicit XmlReader(std::string_view text) : text_(text) {}

  [[noreturn]] void error(const std::string& what) const {
    throw std::runtime_error("XML error at offset " + std::to_string(at_) + ": " + what);
  }
  bool starts(std::string_view prefix) const { return text_.substr(at_, prefix.size()) == prefix; }
  void expect(std::string_view token) {
    if (!starts(token)) error("expected '" + std::string(token) + "'");
    at_ += token.size();
  }
  void skip_space() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
      ++at_;
  }
  void skip_past(std::string_view terminator) {
    const size_t end = text_.find(terminator, at_);
    if (end == std::string_view::npos)
      error("unterminated, expected '" + std::string(terminator) + "'");
    at_ = end + terminator.size();
  }
  // Comments, processing instructions and a DOCTYPE between elements.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<?")) {
        skip_past("?>");
      } else if (starts("<!DOCTYPE")) {
        // The internal subset in [...] may hold '>' characters.
        const size_t bracket = text_.find('[', at_);
        const size_t close = text_.find('>', at_);
        if (bracket != std::string_view::npos && bracket < close) {
          at_ = bracket;
          skip_past("]");
        }
        skip_past(">");
      } else {
        return;
      }
    }
  }
  std::string name() {
    const size_t begin = at_;
    while (at_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[at_])) || text_[at_] == '_' ||
            text_[at_] == ':' || text_[at_] == '-' || text_[at_] == '.')) {
      ++at_;
    }
    if (at_ == begin) error("expected a name");
    return std::string(text_.substr(begin, at_ - begin));
  }
  std::string decode(std::string_view raw) const {
    std::string out;
    for (size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') error("'<' in character data");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const size_t end = raw.find(';', k);
      if (end == std::string_view::npos) error("unterminated entity");
      const std::string_view entity = raw.substr(k + 1, end - k - 1);
      if (entity == "amp")
        out += '&';
      else if (entity == "lt")
        out += '<';
      else if (entity == "gt")
        out += '>';
      else if (entity == "quot")
        out += '"';
      else if (entity == "apos")
        out += '\'';
      else
        error("unknown entity &" + std::string(entity) + ";");
      k = end;
    }
    return out;
  }
  std::unique_ptr<XmlElement> element() {
    expect("<");
    auto node = std::make_unique<XmlElement>();
    node->name = name();
    for (;;) {
      skip_space();
      if (starts("/>")) {
        at_ += 2;
        return node;
      }
      if (starts(">")) {
        ++at_;
        break;
      }
      const std::string key = name();
      skip_space();
      expect("=");
      skip_space();
      if (at_ >= text_.size() || (text_[at_] != '"' && text_[at_] != '\'')) {
        error("attribute value must be quoted");
      }
      const char quote = text_[at_++];
      const size_t end = text_.find(quote, at_);
      if (end == std::string_view::npos) error("unterminated attribute value");
      if (!node->attributes.emplace(key, decode(text_.substr(at_, end - at_))).second) {
        error("duplicate attribute " + key);
      }
      at_ = end + 1;
    }
    for (;;) {
      const size_t next = text_.find('<', at_);
      if (next == std::string_view::npos) error("<" + node->name + "> is not closed");
      node->text += decode(text_.substr(at_, next - at_));
      at_ = next;
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("</")) {
        at_ += 2;
        const std::string closing = name();
        if (closing != node->name) error("</" + closing + "> closes <" + node->name + ">");
        skip_space();
        expect(">");
        return node;
      } else {
        node->children.push_back(element());
      }
    }
  }
  std::unique_ptr<XmlElement> document() {
    skip_misc();
    std::unique_ptr<XmlElement> root = element();
    skip_misc();
    if (at_ != text_.size()) error("content after the root element");
    return root;
  }

  std::string_view text_;
  size_t at_ = 0;
};

}  // namespace gouge::output::testing
