// The text of an XML file as written, for edits that leave everything else byte for byte: the
// start tags in document order (the order in which tinyxml2 visits elements) with where each
// attribute's value and each element's end lie, and a list of splices applied at the end.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace urplan {

class XmlText {
 public:
  struct Attribute {
    std::string name, value;  // value as written (entities not decoded)
    std::size_t begin = 0;    // where the attribute starts (its name), after whitespace
    std::size_t value_begin = 0, value_end = 0;  // inside the quotes
  };
  struct Tag {
    std::string name;
    std::size_t begin = 0;        // '<'
    std::size_t end = 0;          // after the start tag's '>'
    std::size_t close = 0;        // offset of '/>' or '>' that ends the start tag
    std::size_t element_end = 0;  // after the element's end tag (== end when self-closing)
    bool self_closing = false;
    int depth = 0;  // 0 for the root
    std::vector<Attribute> attributes;
    const Attribute* Find(const std::string& name) const;
  };

  // Scans `text`; throws InputError naming `source` and the line for what it cannot read.
  XmlText(std::string text, const std::string& source);

  const std::string& text() const { return text_; }
  const std::vector<Tag>& tags() const { return tags_; }
  // The line (1-based) of an offset.
  int LineOf(std::size_t offset) const;

  // Edits, applied together by Edited(); they must not overlap.
  void SetAttribute(const Tag& tag, const std::string& name, const std::string& value);
  void RemoveAttribute(const Tag& tag, const std::string& name);
  void RemoveElement(const Tag& tag);  // with its line when it stands alone on it
  // Inserts a line (indented like the tag's children) before the element's end tag.
  void InsertChildLine(const Tag& parent, const std::string& line);
  std::string Edited() const;

  static std::string Escape(const std::string& value);

 private:
  struct Splice {
    std::size_t begin, length;
    std::string with;
  };
  std::string ChildIndent(const Tag& parent) const;

  std::string text_;
  std::vector<Tag> tags_;
  std::vector<Splice> splices_;
};

}  // namespace urplan
