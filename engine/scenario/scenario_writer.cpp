// The effective scenario as YAML, written through the structs' visit() so
// that its keys and their order are the reader's. Written by hand rather
// than with YAML::Emitter so that numbers use the shortest exact text and
// the layout stays stable (re-loading and re-writing gives the same bytes):
// the top-level blocks and the tasks as block mappings, everything deeper
// in flow style, lists of blocks one item a line.

#include <concepts>
#include <initializer_list>
#include <sstream>
#include <type_traits>

#include "vsnet/common/format_double.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

std::string quote(const std::string& s) {
  static const char* hex = "0123456789abcdef";
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string list(const double* x, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + format_double(x[i]);
  return out + "]";
}

// The flow text of one plain value.
std::string text(double x) { return format_double(x); }
std::string text(bool b) { return b ? "true" : "false"; }
std::string text(std::int64_t n) { return std::to_string(n); }
std::string text(const std::string& s) { return quote(s); }
std::string text(const Vec3& v) { return list(v.data(), 3); }
std::string text(const std::vector<double>& v) { return list(v.data(), v.size()); }
std::string text(const std::vector<Vec3>& vs) {
  std::string out = "[";
  for (std::size_t i = 0; i < vs.size(); ++i) out += (i ? ", " : "") + text(vs[i]);
  return out + "]";
}
std::string text(const ParamValue& v) {
  switch (v.type) {
    case ParamValue::Type::Number: return format_param_number(v.number);
    case ParamValue::Type::Bool: return text(v.boolean);
    case ParamValue::Type::NumberList: return text(v.numbers);
    case ParamValue::Type::String: break;
  }
  return quote(v.text);  // quoted, so that "0.5" stays a string
}
std::string text(const std::vector<ParamEntry>& params) {
  std::string out = "{";
  for (std::size_t i = 0; i < params.size(); ++i)
    out += (i ? ", " : "") + quote(params[i].key) + ": " + text(params[i].value);
  return out + "}";
}

template <class T>
concept Plain = requires(const T& value) { text(value); };

bool is_file(const Field& field) {
  return field.text == Text::File || field.text == Text::OptionalFile;
}
// An optional file that is not given is left out: `limits: ""` would read
// as "a file named nothing". So is a block still at its default under
// Field::omit_default (those blocks compare with a member operator==).
template <class T>
bool omitted(const T& value, const Field& field) {
  if constexpr (std::is_same_v<T, std::string>)
    return field.text == Text::OptionalFile && value.empty();
  if constexpr (requires(const T& v) { v.operator==(v); })
    return field.omit_default && value == T{};
  return false;
}
// The flow text of a plain field: files as portable_path() writes them.
template <class T>
std::string field_text(const T& value, const Field& field) {
  if constexpr (std::is_same_v<T, std::string>)
    if (is_file(field)) return text(portable_path(value));
  return text(value);
}

// A block in flow style: {key: value, ...}.
class FlowWriter {
 public:
  static constexpr bool kWrites = true;  // visit() may leave out what was never written (approach)
  template <class T>
  void operator()(std::string_view key, const T& value, const Field& field = {}) {
    if (omitted(value, field)) return;
    if constexpr (Plain<T>)
      add(key, field_text(value, field));
    else
      add(key, flow(value));
  }
  template <class Fields>
  void block(std::string_view key, Fields&& fields) {
    FlowWriter inner;
    fields(inner);
    add(key, inner.str());
  }
  template <class E>
  void choice(E&, std::initializer_list<std::pair<std::string_view, std::type_identity_t<E>>>) {}
  void reserved(std::string_view) {}

  std::string str() const { return "{" + out_ + "}"; }

  template <class T>
  static std::string flow(const T& value) {
    if constexpr (Plain<T>) {
      return text(value);
    } else if constexpr (requires { value.begin(); }) {
      std::string out = "[";
      for (const auto& item : value) out += (out.size() > 1 ? ", " : "") + flow(item);
      return out + "]";
    } else {
      FlowWriter inner;
      const_cast<T&>(value).visit(inner);  // visit() only reads through a writer
      return inner.str();
    }
  }

 private:
  void add(std::string_view key, const std::string& value) {
    out_ += (out_.empty() ? "" : ", ") + std::string(key) + ": " + value;
  }
  std::string out_;
};

// A block in block style: one `key: value` line a field, at `indent`; the
// first line of a list item starts with `- ` instead. Blocks at the top
// level (depth 0) and the items of its lists are block mappings too.
class BlockWriter {
 public:
  static constexpr bool kWrites = true;
  BlockWriter(std::ostringstream& out, int depth, std::string indent, std::string first_prefix)
      : out_(out), depth_(depth), indent_(std::move(indent)), prefix_(std::move(first_prefix)) {}

  template <class T>
  void operator()(std::string_view key, const T& value, const Field& field = {}) {
    if (omitted(value, field)) return;
    if constexpr (Plain<T>) {
      line(std::string(key) + ": " + field_text(value, field));
    } else if constexpr (requires { value.begin(); }) {
      list(key, value);
    } else if (depth_ == 0) {
      line(std::string(key) + ":");
      BlockWriter inner(out_, depth_ + 1, indent_ + "  ", "");
      const_cast<T&>(value).visit(inner);  // visit() only reads through a writer
    } else {
      line(std::string(key) + ": " + FlowWriter::flow(value));
    }
  }
  template <class Fields>
  void block(std::string_view key, Fields&& fields) {
    FlowWriter inner;
    fields(inner);
    line(std::string(key) + ": " + inner.str());
  }
  template <class E>
  void choice(E&, std::initializer_list<std::pair<std::string_view, std::type_identity_t<E>>>) {}
  template <class T>
  void one_or_list(std::string_view, std::string_view many, const std::vector<T>& items,
                   const Field&) {
    list(many, items);
  }
  void reserved(std::string_view) {}

 private:
  template <class T>
  void list(std::string_view key, const std::vector<T>& items) {
    line(std::string(key) + ":" + (items.empty() ? " []" : ""));
    for (const T& item : items) {
      if (depth_ == 0) {
        BlockWriter inner(out_, depth_ + 1, indent_ + "    ", indent_ + "  - ");
        const_cast<T&>(item).visit(inner);
      } else {
        out_ << indent_ << "  - " << FlowWriter::flow(item) << "\n";
      }
    }
  }
  void line(const std::string& s) {
    out_ << (prefix_.empty() ? indent_ : prefix_) << s << "\n";
    prefix_.clear();
  }

  std::ostringstream& out_;
  int depth_;
  std::string indent_;
  std::string prefix_;  // the first line's indent, "  - " for a list item
};

}  // namespace

std::string to_yaml(const Scenario& s) {
  std::ostringstream y;
  BlockWriter root(y, 0, "", "");
  const_cast<Scenario&>(s).visit(root);  // visit() only reads through a writer
  return y.str();
}

}  // namespace vsnet
