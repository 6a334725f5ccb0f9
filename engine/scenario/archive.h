#pragma once
// The vocabulary of the scenario schema. Each config struct in scenario.h
// names its fields once, in a template `visit(Archive& a)` (Drake's
// Serialize(Archive*) idea), the comment above each field being its schema.
// That one visit drives three archives, so they cannot drift apart:
//   - the key list: the keys a block allows, for "unknown key" errors;
//   - the reader (scenario.cpp): types, ranges and messages, in visit order;
//   - the writer (scenario_writer.cpp): effective_scenario.yaml, in visit order.
//
// What an archive offers a visit:
//   a(key, value, field)      one field; how it is read follows its C++ type
//                             (number, bool, string, Vec3, list, nested struct)
//   a.block(key, fields)      a nested mapping whose fields `fields(a)` visits
//                             (for fields kept flat in the struct)
//   a.choice(kind, options)   exactly one of several keys is given; it sets `kind`
//   a.one_or_list(one, many, list, field)
//                             `one: {...}` or `many: [{...}, ...]`, never both
//   a.reserved(key)           allowed here, read before the visit (variants)

#include <string_view>

namespace vsnet {

/// The range a number (or each number of a vector) must lie in.
enum class Range { Any, Positive, NonNegative };

/// Whether a key may be left out.
enum class Need {
  Optional,   // missing: the default stays
  Required,   // missing: "expected <what> (required), got nothing"
  WithBlock,  // required where its block is (a task's goal pose needs xyz and rpy)
};

/// What a string must be.
enum class Text {
  Any,
  Name,          // [a-z0-9_-]+ (a scenario's name: folders are named after it)
  PluginName,    // a plugin name, never a path: plugins are found on the plugin path
  File,          // an existing file, relative to the scenario's folder (or `bundled:REL`,
                 // a bundled asset); read as absolute, written as portable_path() gives it
  OptionalFile,  // as File, but "" means none (and is not written)
};

/// How one field is read and checked. Messages quote `what`, `non_empty` and
/// `unit`. Written in visit() with the field:: makers below, joined with |:
///   a("radius", radius, field::required("a radius [m]") | field::positive("[m]"));
struct Field {
  Need need = Need::Optional;
  std::string_view what;       // the value as messages name it ("a scenario name")
  std::string_view non_empty;  // set: "" or [] is an error, "expected <non_empty>, got ..."
  Range range = Range::Any;
  std::string_view unit;       // "[m]": follows the expectation in number errors
  Text text = Text::Any;
  bool unit_vector = false;    // Vec3: non-zero, normalised on load
  std::string_view unique;     // a list of named blocks: "obstacle name", each name once
  bool omit_default = false;   // the writer leaves the key out while it holds its default

  /// A copy with `member` set to `value` (the makers below are built with it).
  template <class T, class V>
  constexpr Field set(T Field::*member, V value) const {
    Field copy = *this;
    copy.*member = value;
    return copy;
  }
};

/// Both specifications: what `right` sets wins over `left`.
constexpr Field operator|(Field left, const Field& right) {
  const Field unset;
  if (right.need != unset.need) left.need = right.need;
  if (!right.what.empty()) left.what = right.what;
  if (!right.non_empty.empty()) left.non_empty = right.non_empty;
  if (right.range != unset.range) left.range = right.range;
  if (!right.unit.empty()) left.unit = right.unit;
  if (right.text != unset.text) left.text = right.text;
  left.unit_vector = left.unit_vector || right.unit_vector;
  if (!right.unique.empty()) left.unique = right.unique;
  left.omit_default = left.omit_default || right.omit_default;
  return left;
}

namespace field {

/// Must be given; a missing one is "expected <what> (required), got nothing".
constexpr Field required(std::string_view what) {
  return Field{}.set(&Field::need, Need::Required).set(&Field::what, what);
}
/// Must be given where its block is required (Need::WithBlock).
constexpr Field with_block(std::string_view what) {
  return Field{}.set(&Field::need, Need::WithBlock).set(&Field::what, what);
}
/// A list: anything else is "expected <what>, got ...".
constexpr Field list(std::string_view what) { return Field{}.set(&Field::what, what); }
/// "" or [] is "expected <what>, got ...".
constexpr Field non_empty(std::string_view what) { return Field{}.set(&Field::non_empty, what); }
/// A number (or each number of a vector) > 0; `unit` ("[m]") is shown in messages.
constexpr Field positive(std::string_view unit = "") {
  return Field{}.set(&Field::range, Range::Positive).set(&Field::unit, unit);
}
/// A number >= 0.
constexpr Field non_negative(std::string_view unit = "") {
  return Field{}.set(&Field::range, Range::NonNegative).set(&Field::unit, unit);
}
/// What a string must be.
constexpr Field text(Text rule) { return Field{}.set(&Field::text, rule); }
/// A non-zero Vec3, normalised on load.
constexpr Field unit_vector() { return Field{}.set(&Field::unit_vector, true); }
/// The items of a list of named blocks have different names; `what`
/// ("obstacle name") names them in messages.
constexpr Field unique(std::string_view what) { return Field{}.set(&Field::unique, what); }

/// effective_scenario.yaml leaves the key out while its value is the
/// default (blocks added after the first release, such as `motion` and
/// `perception`, so that the effective scenarios of older files stay as
/// they were); reading it back gives the same value either way.
constexpr Field omitted_if_default() { return Field{}.set(&Field::omit_default, true); }

}  // namespace field

}  // namespace vsnet
