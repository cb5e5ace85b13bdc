#include "src/edit/xml_text.h"

#include <algorithm>
#include <cctype>

#include "src/core/types.h"

namespace urplan {
namespace {

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
         c == '.';
}

}  // namespace

const XmlText::Attribute* XmlText::Tag::Find(const std::string& n) const {
  for (const Attribute& a : attributes) {
    if (a.name == n) return &a;
  }
  return nullptr;
}

XmlText::XmlText(std::string text, const std::string& source) : text_(std::move(text)) {
  const std::string& t = text_;
  auto fail = [&](std::size_t at, const std::string& what) {
    throw InputError(source + ":" + std::to_string(LineOf(at)) + ": " + what);
  };
  std::vector<std::size_t> open;  // indices into tags_ of elements not yet closed
  std::size_t i = 0;
  while ((i = t.find('<', i)) != std::string::npos) {
    if (t.compare(i, 4, "<!--") == 0) {
      const std::size_t e = t.find("-->", i + 4);
      if (e == std::string::npos) fail(i, "unterminated comment");
      i = e + 3;
    } else if (t.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t e = t.find("]]>", i + 9);
      if (e == std::string::npos) fail(i, "unterminated CDATA section");
      i = e + 3;
    } else if (t.compare(i, 2, "<?") == 0 || t.compare(i, 2, "<!") == 0) {
      const std::size_t e = t.find('>', i + 2);
      if (e == std::string::npos) fail(i, "unterminated declaration");
      i = e + 1;
    } else if (t.compare(i, 2, "</") == 0) {
      const std::size_t e = t.find('>', i + 2);
      if (e == std::string::npos || open.empty()) fail(i, "unexpected end tag");
      tags_[open.back()].element_end = e + 1;
      open.pop_back();
      i = e + 1;
    } else {
      Tag tag;
      tag.begin = i;
      std::size_t p = i + 1;
      while (p < t.size() && IsNameChar(t[p])) ++p;
      tag.name = t.substr(i + 1, p - i - 1);
      if (tag.name.empty()) fail(i, "a '<' that starts no tag");
      tag.depth = static_cast<int>(open.size());
      while (true) {
        while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
        if (p >= t.size()) fail(i, "unterminated tag <" + tag.name + ">");
        if (t[p] == '>' || t.compare(p, 2, "/>") == 0) break;
        Attribute a;
        a.begin = p;
        while (p < t.size() && IsNameChar(t[p])) ++p;
        a.name = t.substr(a.begin, p - a.begin);
        while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
        if (a.name.empty() || p >= t.size() || t[p] != '=') fail(p, "malformed attribute");
        ++p;
        while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
        if (p >= t.size() || (t[p] != '"' && t[p] != '\'')) fail(p, "unquoted attribute value");
        const char quote = t[p];
        const std::size_t e = t.find(quote, p + 1);
        if (e == std::string::npos) fail(p, "unterminated attribute value");
        a.value_begin = p + 1;
        a.value_end = e;
        a.value = t.substr(p + 1, e - p - 1);
        tag.attributes.push_back(a);
        p = e + 1;
      }
      tag.close = p;
      tag.self_closing = t[p] == '/';
      tag.end = p + (tag.self_closing ? 2 : 1);
      tag.element_end = tag.end;
      tags_.push_back(tag);
      if (!tag.self_closing) open.push_back(tags_.size() - 1);
      i = tag.end;
    }
  }
  if (!open.empty())
    fail(tags_[open.back()].begin, "<" + tags_[open.back()].name + "> is never closed");
}

int XmlText::LineOf(std::size_t offset) const {
  return 1 + static_cast<int>(
                 std::count(text_.begin(), text_.begin() + std::min(offset, text_.size()), '\n'));
}

std::string XmlText::Escape(const std::string& value) {
  std::string out;
  for (const char c : value) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void XmlText::SetAttribute(const Tag& tag, const std::string& name, const std::string& value) {
  if (const Attribute* a = tag.Find(name)) {
    splices_.push_back({a->value_begin, a->value_end - a->value_begin, Escape(value)});
  } else {
    // After the last attribute (or the name), before '/>' or '>'.
    const std::size_t at = tag.attributes.empty() ? tag.begin + 1 + tag.name.size()
                                                  : tag.attributes.back().value_end + 1;
    splices_.push_back({at, 0, " " + name + "=\"" + Escape(value) + "\""});
  }
}

void XmlText::RemoveAttribute(const Tag& tag, const std::string& name) {
  const Attribute* a = tag.Find(name);
  if (!a) return;
  std::size_t begin = a->begin;
  while (begin > 0 && std::isspace(static_cast<unsigned char>(text_[begin - 1]))) --begin;
  splices_.push_back({begin, a->value_end + 1 - begin, ""});
}

void XmlText::RemoveElement(const Tag& tag) {
  std::size_t begin = tag.begin, end = tag.element_end;
  // The whole line when the element stands alone on it.
  std::size_t line_begin = begin;
  while (line_begin > 0 && (text_[line_begin - 1] == ' ' || text_[line_begin - 1] == '\t')) {
    --line_begin;
  }
  std::size_t line_end = end;
  while (line_end < text_.size() && (text_[line_end] == ' ' || text_[line_end] == '\t')) ++line_end;
  if ((line_begin == 0 || text_[line_begin - 1] == '\n') &&
      (line_end == text_.size() || text_[line_end] == '\n')) {
    begin = line_begin;
    end = line_end < text_.size() ? line_end + 1 : line_end;
  }
  splices_.push_back({begin, end - begin, ""});
}

std::string XmlText::ChildIndent(const Tag& parent) const {
  // The indentation of the parent's first child tag, else the parent's plus two spaces.
  auto indent_of = [&](std::size_t at) {
    std::size_t b = at;
    while (b > 0 && (text_[b - 1] == ' ' || text_[b - 1] == '\t')) --b;
    return text_.substr(b, at - b);
  };
  for (const Tag& t : tags_) {
    if (t.begin > parent.begin && t.begin < parent.element_end && t.depth == parent.depth + 1) {
      return indent_of(t.begin);
    }
  }
  return indent_of(parent.begin) + "  ";
}

void XmlText::InsertChildLine(const Tag& parent, const std::string& line) {
  // The end tag's offset: the last '<' before element_end.
  const std::size_t end_tag = text_.rfind('<', parent.element_end - 1);
  std::size_t line_begin = end_tag;
  while (line_begin > 0 && (text_[line_begin - 1] == ' ' || text_[line_begin - 1] == '\t')) {
    --line_begin;
  }
  if (line_begin > 0 && text_[line_begin - 1] == '\n') {
    splices_.push_back({line_begin, 0, ChildIndent(parent) + line + "\n"});
  } else {
    splices_.push_back({end_tag, 0, "\n" + ChildIndent(parent) + line + "\n"});
  }
}

std::string XmlText::Edited() const {
  std::vector<Splice> sorted = splices_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Splice& a, const Splice& b) { return a.begin < b.begin; });
  std::string out;
  std::size_t at = 0;
  for (const Splice& s : sorted) {
    if (s.begin < at) throw std::logic_error("XmlText: overlapping edits");
    out.append(text_, at, s.begin - at);
    out += s.with;
    at = s.begin + s.length;
  }
  out.append(text_, at, std::string::npos);
  return out;
}

}  // namespace urplan
