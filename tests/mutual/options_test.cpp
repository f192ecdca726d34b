// The [interference] keys of the mutual mode (sim::readMutualOptions): defaults, values, the
// errors naming the key, and the contract with the strip method's reader on the same table
// (it finishes the table, so the mutual keys must have been asked for first).
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/toml_reader.h"
#include "sim/interference_strip.h"
#include "sim/mutual_interference.h"

namespace storesep::sim {
namespace {

core::TomlDocument doc(const std::string& text) {
  return core::TomlDocument::parseString("[interference]\n" + text, "case.toml");
}

TEST(MutualOptions, DefaultsAreStripMode) {
  const auto d = doc("stations = 21\n");
  const auto t = d.root().table("interference");
  const MutualOptions o = readMutualOptions(t);
  EXPECT_EQ(o.mode, InterferenceMode::Strip);
  EXPECT_EQ(o.switch_distance_m, 1.0);
  EXPECT_EQ(o.handover_m, 0.5);
  EXPECT_EQ(o.store_panel_size_m, 0.1);
  EXPECT_EQ(o.coupled.method, panel::CoupledMethod::Gmres);
  EXPECT_EQ(o.coupled.cluster_theta, panel::kDefaultClusterTheta);
  EXPECT_EQ(o.store_fins, StoreFins::Sheet);
  EXPECT_NO_THROW(readInterferenceOptions(t));
}

TEST(MutualOptions, ReadsEveryKeyAndLeavesTheTableToTheStripReader) {
  const auto d = doc(
      "mode = \"mutual\"\nmutual_switch_distance_m = 2.5\nmutual_handover_m = 0\n"
      "store_panel_size_m = 0.08\nmutual_far_field_factor = 0\nmutual_solver = \"schur\"\n"
      "mutual_tolerance = 1e-10\nstore_fins = \"thick\"\nstations = 21\nmutual_cluster_theta = 0\n");
  const auto t = d.root().table("interference");
  const MutualOptions o = readMutualOptions(t);
  EXPECT_EQ(o.mode, InterferenceMode::Mutual);
  EXPECT_EQ(o.switch_distance_m, 2.5);
  EXPECT_EQ(o.handover_m, 0.0);
  EXPECT_EQ(o.store_panel_size_m, 0.08);
  EXPECT_EQ(o.coupled.far_field_factor, 0.0);
  EXPECT_EQ(o.coupled.method, panel::CoupledMethod::Schur);
  EXPECT_EQ(o.coupled.tolerance, 1e-10);
  EXPECT_EQ(o.coupled.cluster_theta, 0.0);
  EXPECT_EQ(o.store_fins, StoreFins::Thick);
  EXPECT_EQ(o.store_fins_loc.line, 9);  // where the key is, for the sheets' errors
  // The strip reader finishes the table: the mutual keys were asked for, so no error.
  EXPECT_NO_THROW(readInterferenceOptions(t));
  // Without readMutualOptions first, the same table is refused (unknown key "mode").
  const auto d2 = doc("mode = \"mutual\"\n");
  EXPECT_THROW(readInterferenceOptions(d2.root().table("interference")), core::InputError);
}

TEST(MutualOptions, BadValuesNameTheKey) {
  const std::pair<const char*, const char*> bad[] = {
      {"mode = \"both\"\n", "mode"},
      {"mutual_switch_distance_m = 0\n", "mutual_switch_distance_m"},
      {"mutual_handover_m = -1\n", "mutual_handover_m"},
      {"store_panel_size_m = -0.1\n", "store_panel_size_m"},
      {"mutual_far_field_factor = -2\n", "mutual_far_field_factor"},
      {"mutual_solver = \"lu\"\n", "mutual_solver"},
      {"mutual_tolerance = 0.5\n", "mutual_tolerance"},
      {"mutual_cluster_theta = -0.1\n", "mutual_cluster_theta"},
      {"mutual_cluster_theta = 0.9\n", "mutual_cluster_theta"},
      {"store_fins = \"plate\"\n", "store_fins"},
      {"store_fins = 1\n", "store_fins"},
  };
  for (const auto& [text, key] : bad) {
    SCOPED_TRACE(text);
    const auto d = doc(text);
    try {
      (void)readMutualOptions(d.root().table("interference"));
      ADD_FAILURE() << "no error";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      // file:line (the key is on line 2, after "[interference]")
      EXPECT_NE(std::string(e.what()).find("case.toml:2"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace storesep::sim
