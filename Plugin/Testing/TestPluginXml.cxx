// Plugin/IsoKD.xml against the classes it drives: every enumeration lists exactly the values of
// Core's enum with the labels of its name table (EnumNames.h), and every default is the VTK
// object's own default. A renamed constant or a new method shows up here, not in the GUI.
#include "vtkIsoKdTreeFilter.h"
#include "vtkIsoRayCastMapper.h"

#include "isokd/KdTree.h"
#include "isokd/Types.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>

namespace
{
/// The property element called `name` anywhere below `root`; nullptr if none.
vtkXMLDataElement* findProperty(vtkXMLDataElement* root, const std::string& name)
{
  for (int n = 0; n < root->GetNumberOfNestedElements(); ++n)
  {
    vtkXMLDataElement* child = root->GetNestedElement(n);
    const char* attribute = child->GetAttribute("name");
    if (std::string(child->GetName()).find("VectorProperty") != std::string::npos && attribute && name == attribute)
    {
      return child;
    }
    if (vtkXMLDataElement* found = findProperty(child, name))
    {
      return found;
    }
  }
  return nullptr;
}

vtkSmartPointer<vtkXMLDataElement> readPluginXml()
{
  return vtkSmartPointer<vtkXMLDataElement>::Take(vtkXMLUtilities::ReadElementFromFile(ISOKD_PLUGIN_XML));
}

/// value -> text of the property's EnumerationDomain.
std::map<int, std::string> enumeration(vtkXMLDataElement* property)
{
  std::map<int, std::string> entries;
  vtkXMLDataElement* domain = property->FindNestedElementWithName("EnumerationDomain");
  EXPECT_NE(domain, nullptr);
  for (int n = 0; domain && n < domain->GetNumberOfNestedElements(); ++n)
  {
    vtkXMLDataElement* entry = domain->GetNestedElement(n);
    int value = -1;
    EXPECT_TRUE(entry->GetScalarAttribute("value", value));
    EXPECT_TRUE(entries.emplace(value, entry->GetAttribute("text")).second) << "value " << value << " twice";
  }
  return entries;
}

template<class E>
std::map<int, std::string> table()
{
  std::map<int, std::string> entries;
  for (const isokd::EnumEntry<E>& e : isokd::EnumTable<E>::entries)
  {
    entries.emplace(int(e.value), e.label); // aliases keep the first label
  }
  return entries;
}

int defaultValue(vtkXMLDataElement* property)
{
  int value = -1;
  EXPECT_TRUE(property->GetScalarAttribute("default_values", value)) << property->GetAttribute("name");
  return value;
}

TEST(PluginXml, EnumerationsAreCoresNameTables)
{
  const vtkSmartPointer<vtkXMLDataElement> xml = readPluginXml();
  ASSERT_NE(xml, nullptr) << ISOKD_PLUGIN_XML;
  const std::map<std::string, std::map<int, std::string>> expected = {
    { "SplitMethod", table<isokd::SplitPolicy>() },
    { "SahCostFormula", table<isokd::SahCost>() },
    { "IsoKDIntersectionMethod", table<isokd::IntersectionMethod>() },
    { "IsoKDAcceleration", table<isokd::Acceleration>() },
  };
  for (const auto& [name, entries] : expected)
  {
    vtkXMLDataElement* property = findProperty(xml, name);
    ASSERT_NE(property, nullptr) << name;
    EXPECT_EQ(enumeration(property), entries) << name;
  }
}

TEST(PluginXml, DefaultsAreTheVtkObjectsDefaults)
{
  const vtkSmartPointer<vtkXMLDataElement> xml = readPluginXml();
  ASSERT_NE(xml, nullptr) << ISOKD_PLUGIN_XML;
  vtkNew<vtkIsoKdTreeFilter> filter;
  vtkNew<vtkIsoRayCastMapper> mapper; // the representation's defaults are its mapper's
  const std::map<std::string, int> expected = {
    { "SplitMethod", filter->GetSplitMethod() },
    { "LeafSize", filter->GetLeafSize() },
    { "SahCostFormula", filter->GetSahCostFormula() },
    { "NumberOfThreads", filter->GetNumberOfThreads() },
    { "IsoKDIntersectionMethod", mapper->GetIntersectionMethod() },
    { "IsoKDAcceleration", mapper->GetAcceleration() },
    { "IsoKDLeafSize", mapper->GetLeafSize() },
    { "IsoKDGridCellSize", mapper->GetGridCellSize() },
    { "IsoKDThreads", mapper->GetNumberOfThreads() },
    { "IsoKDImageSampleDistance", mapper->GetImageSampleDistance() },
    { "IsoKDShadows", mapper->GetShadows() },
    { "IsoKDAmbientOcclusionSamples", mapper->GetAmbientOcclusionSamples() },
    { "IsoKDAmbientOcclusionRadius", int(mapper->GetAmbientOcclusionRadius()) },
  };
  for (const auto& [name, value] : expected)
  {
    vtkXMLDataElement* property = findProperty(xml, name);
    ASSERT_NE(property, nullptr) << name;
    EXPECT_EQ(defaultValue(property), value) << name;
  }
  EXPECT_EQ(filter->GetLeafSize(), isokd::KdTreeOptions{}.leafSize);
  EXPECT_EQ(mapper->GetLeafSize(), isokd::KdTreeOptions{}.leafSize);
}
} // namespace
