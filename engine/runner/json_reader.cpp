#include "vsnet/runner/json_reader.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vsnet {
namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  FlatJson parse() {
    value("");
    skip();
    if (i_ != s_.size()) fail("trailing characters");
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("offset " + std::to_string(i_) + ": " + what);
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  std::string string() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (i_ + 4 > s_.size() ||
                s_.substr(i_, 4).find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
              fail("bad \\u escape");
            const unsigned code = std::stoul(s_.substr(i_, 4), nullptr, 16);
            i_ += 4;
            // result files only escape control characters; keep others as '?'
            out += code < 0x80 ? static_cast<char>(code) : '?';
            break;
          }
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  void value(const std::string& path, std::size_t depth = 0) {
    skip();
    if (i_ >= s_.size()) fail("unexpected end");
    // the reader recurses per level: bound it (a result.json nests 3 deep)
    if (depth > kMaxJsonDepth) fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      if (eat('}')) return;
      do {
        skip();
        const std::string key = string();
        expect(':');
        value(path.empty() ? key : path + "." + key, depth + 1);
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      if (eat(']')) return;
      int index = 0;
      do {
        value(path + "[" + std::to_string(index++) + "]", depth + 1);
      } while (eat(','));
      expect(']');
    } else if (c == '"') {
      out_[path] = {JsonScalar::Type::String, string()};
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      const bool t = s_[i_] == 't';
      i_ += t ? 4 : 5;
      out_[path] = {JsonScalar::Type::Bool, t ? "true" : "false"};
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
      out_[path] = {JsonScalar::Type::Null, ""};
    } else {
      const std::size_t start = i_;
      while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' ||
                                s_[i_] == '+' || s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E'))
        ++i_;
      if (i_ == start) fail("unexpected character");
      out_[path] = {JsonScalar::Type::Number, s_.substr(start, i_ - start)};
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
  FlatJson out_;
};

}  // namespace

FlatJson parse_flat_json(const std::string& text) { return Parser(text).parse(); }

FlatJson read_flat_json(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxJsonBytes)
    throw std::runtime_error(path + ": expected at most " + std::to_string(kMaxJsonBytes) +
                             " bytes of JSON, got " + std::to_string(bytes));
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_flat_json(ss.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace vsnet
