// The name tables (EnumNames.h) of every Core enum: each value has a name and a label, names
// parse back to their value, aliases parse, anything else is refused with the list of choices.
#include "isokd/KdTree.h"
#include "kernels/FirstHit.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace
{
using namespace isokd;

template<class E>
void expectCompleteTable(int valueCount)
{
  std::set<int> values;
  std::set<std::string> names, labels;
  for (const EnumEntry<E>& e : EnumTable<E>::entries)
  {
    EXPECT_TRUE(names.insert(e.name).second) << "name '" << e.name << "' twice";
    EXPECT_EQ(parseName<E>(e.name), e.value) << e.name;
    if (values.insert(int(e.value)).second)
    {
      EXPECT_TRUE(labels.insert(e.label).second) << "label '" << e.label << "' twice";
      EXPECT_STREQ(nameOf(e.value), e.name);
      EXPECT_STREQ(labelOf(e.value), e.label);
    }
  }
  // Every value from 0 on is in the table, and names lists each once.
  EXPECT_EQ(int(values.size()), valueCount);
  EXPECT_EQ(*values.rbegin(), valueCount - 1);
  EXPECT_EQ(int(namesOf<E>().size()), valueCount);
  EXPECT_THROW(parseName<E>("no such name"), InvalidInput);
}

TEST(EnumNames, EveryEnumHasOneCompleteTable)
{
  expectCompleteTable<IntersectionMethod>(4);
  expectCompleteTable<Acceleration>(3);
  expectCompleteTable<SplitPolicy>(3);
  expectCompleteTable<SahCost>(3);
  expectCompleteTable<ScalarType>(8);
}

TEST(EnumNames, ChoicesInTableOrderAliasesAccepted)
{
  EXPECT_EQ(namesOf<IntersectionMethod>(), (std::vector<std::string>{ "exact", "neubauer", "linear", "midpoint" }));
  EXPECT_EQ(namesOf<Acceleration>(), (std::vector<std::string>{ "kdtree", "grid", "none" }));
  EXPECT_EQ(parseName<ScalarType>("float32"), ScalarType::Float32);
  EXPECT_STREQ(nameOf(ScalarType::Float32), "float");
  try
  {
    parseName<SplitPolicy>("bvh");
    FAIL() << "no exception";
  }
  catch (const InvalidInput& e)
  {
    EXPECT_STREQ(e.what(), "unknown split policy 'bvh' (expected midpoint, sah or hybrid)");
  }
}
} // namespace
