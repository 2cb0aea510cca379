#pragma once
// valvesim demos-from-bag: demonstrations from ROS bags, such as run --bag writes
// (app/bag_export.hpp) or a recording of a real arm, for valvesim learn.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace valvesim {

struct DemosFromBagOptions {
  std::vector<std::filesystem::path> bags;   // required: one demonstration each
  std::string topic = "/end_effector/pose";  // geometry_msgs/PoseStamped of E in frame "V"
  std::filesystem::path out_dir = "out/demos";
};

/// Writes out_dir/demo_NN.csv (scenarios/demonstration_io.hpp) from every pose of the topic in
/// bag NN, the angles unwrapped, published as a whole. Throws UsageError (exit 2, nothing
/// written) for a bag that cannot be read, a missing topic or one of another type, poses in a
/// frame other than V, or fewer than 2 poses; OutputError when the folder cannot be written.
int DemosFromBagCommand(const DemosFromBagOptions& options, std::ostream& out);

}  // namespace valvesim
