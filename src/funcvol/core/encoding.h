// core/encoding: the names of the encoder's choices, shared by every layer that stores, reads or
// shows them (fit, codec, io, the apps). One enum per choice; the strings are what the container's
// META and the CLI spell, in one table per enum.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "funcvol/core/error.h"

namespace funcvol {

// y_unit = (y − offset) / scale per step: the paper's Y_max ("max") or the value range ("range").
enum class Normalize : std::uint8_t { Max = 0, Range = 1 };
// The LM cost of a fit: H1 (paper Eq. 8: values and gradients) or L2 (values only).
enum class Norm : std::uint8_t { H1 = 0, L2 = 1 };
// The basis functions' shape (paper §3.3): axis-aligned ellipsoids (the paper's; 7 parameters) or
// ellipsoids of any orientation (the "arbitrary directional ellipsoids" it names as a drop-in).
enum class Basis : std::uint8_t { Axis = 0, Oriented = 1 };
// Time-dependent encoding (paper §3.2: modes 1–3) or independent encoding (every step mode 3).
enum class Temporal : std::uint8_t { DE = 0, IE = 1 };
// How DE picks a step's frame: the paper's three rules (α, e_th), or the frame of fewest bytes
// that meets e_th among skip, update, residual and independent (codec/temporal_encoder.h).
enum class Modes : std::uint8_t { Paper = 0, Rate = 1 };

template <class E>
struct EnumNames;
// The enums that have a name table (so that the templates below never take an int).
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  EnumNames<E>::names;
};
template <>
struct EnumNames<Normalize> {
  static constexpr std::array<std::string_view, 2> names{"max", "range"};
};
template <>
struct EnumNames<Norm> {
  static constexpr std::array<std::string_view, 2> names{"h1", "l2"};
};
template <>
struct EnumNames<Basis> {
  static constexpr std::array<std::string_view, 2> names{"axis", "oriented"};
};
template <>
struct EnumNames<Temporal> {
  static constexpr std::array<std::string_view, 2> names{"de", "ie"};
};
template <>
struct EnumNames<Modes> {
  static constexpr std::array<std::string_view, 2> names{"paper", "rate"};
};

// The name of a value ("?" for a number no enumerator has, e.g. a corrupt byte).
template <NamedEnum E>
constexpr std::string_view name_of(E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < EnumNames<E>::names.size() ? EnumNames<E>::names[i] : std::string_view("?");
}
template <NamedEnum E>
const char* to_string(E e) {
  return name_of(e).data();  // the table's literals are NUL-terminated
}
// The value a name spells; nullopt when it is none of the table's.
template <NamedEnum E>
constexpr std::optional<E> enum_from_string(std::string_view name) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i)
    if (EnumNames<E>::names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}
// "a or b" / "a, b or c": the choices, for messages.
template <NamedEnum E>
std::string enum_choices();
// The value `name` spells; throws Error "unknown WHAT 'name' (a or b)" when it is none of them.
template <NamedEnum E>
E parse_choice(std::string_view name, std::string_view what) {
  if (const auto e = enum_from_string<E>(name)) return *e;
  throw Error("unknown " + std::string(what) + " '" + std::string(name) + "' (" +
              enum_choices<E>() + ")");
}
template <NamedEnum E>
std::string enum_choices() {
  std::string s;
  const auto& n = EnumNames<E>::names;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (i > 0) s += i + 1 == n.size() ? " or " : ", ";
    s += n[i];
  }
  return s;
}

}  // namespace funcvol
