// One name table per enum: the command-line name, the label shown by VTK's PrintSelf and
// ParaView's property panel, and the value. Each enum's header specialises EnumTable beside the
// enum; names, labels, parsing and the CLI's choice lists all come from that one table (a test
// checks Plugin/IsoKD.xml against it).
#pragma once

#include "isokd/InvalidInput.h"

#include <string>
#include <string_view>
#include <vector>

namespace isokd
{

template<class E>
struct EnumEntry
{
  E value;
  const char* name;  ///< command-line and report name
  const char* label; ///< human-readable label (VTK PrintSelf, ParaView)
};

/// Specialised beside each enum: `static constexpr const char* kind` (for messages) and
/// `static constexpr EnumEntry<E> entries[]`, every value at least once; a later entry with
/// the value of an earlier one is an alias accepted by parseName.
template<class E>
struct EnumTable;

/// The (first) entry of `value`; nullptr for a value not in the table.
template<class E>
const EnumEntry<E>* entryOf(E value)
{
  for (const EnumEntry<E>& e : EnumTable<E>::entries)
  {
    if (e.value == value)
    {
      return &e;
    }
  }
  return nullptr;
}

template<class E>
const char* nameOf(E value)
{
  const EnumEntry<E>* e = entryOf(value);
  return e ? e->name : "unknown";
}

template<class E>
const char* labelOf(E value)
{
  const EnumEntry<E>* e = entryOf(value);
  return e ? e->label : "unknown";
}

/// The names of the values in table order, aliases left out (the CLI's choice lists).
template<class E>
std::vector<std::string> namesOf()
{
  std::vector<std::string> names;
  for (const EnumEntry<E>& e : EnumTable<E>::entries)
  {
    if (entryOf(e.value) == &e)
    {
      names.emplace_back(e.name);
    }
  }
  return names;
}

/// The value called `name` (or one of its aliases); throws InvalidInput naming the choices.
template<class E>
E parseName(std::string_view name)
{
  for (const EnumEntry<E>& e : EnumTable<E>::entries)
  {
    if (name == e.name)
    {
      return e.value;
    }
  }
  const std::vector<std::string> names = namesOf<E>();
  std::string expected;
  for (std::size_t n = 0; n < names.size(); ++n)
  {
    expected += (n == 0 ? "" : (n + 1 == names.size() ? " or " : ", ")) + names[n];
  }
  throw InvalidInput(
    std::string("unknown ") + EnumTable<E>::kind + " '" + std::string(name) + "' (expected " + expected + ")");
}

} // namespace isokd
