#include "app/bag_commands.hpp"

#include <cstdio>

#include "app/commands.hpp"
#include "app/rosbag/bag_io.hpp"
#include "app/staged_folder.hpp"
#include "core/demonstration.hpp"
#include "core/frames.hpp"
#include "scenarios/demonstration_io.hpp"

namespace valvesim {
namespace {

Demonstration DemonstrationFromBag(const std::filesystem::path& file, const std::string& topic) {
  std::vector<bag::StampedPose> poses;
  try {
    poses = bag::ReadPoses(file.string(), topic);
  } catch (const bag::BagError& e) {
    throw UsageError(file.string() + ": " + e.what());
  }
  Demonstration d;
  d.source = file.string() + " " + topic;
  for (const bag::StampedPose& pose : poses) {
    if (pose.frame_id != "V") {
      throw UsageError(file.string() + ": " + topic + " has a pose in frame \"" + pose.frame_id +
                       "\" at t = " + std::to_string(pose.t_s) +
                       " s; a demonstration is the pose of E in the valve frame \"V\"");
    }
    const auto& q = pose.q_xyzw;
    const Eigen::Quaterniond q_VE(q[3], q[0], q[1], q[2]);  // Eigen: (w, x, y, z)
    d.t_s.push_back(pose.t_s);
    d.p_VE_V_m.emplace_back(pose.p_m[0], pose.p_m[1], pose.p_m[2]);
    d.rpy_VE_rad.push_back(RpyFromRotation(q_VE.normalized().toRotationMatrix()));
  }
  UnwrapDemonstration(&d);
  if (const std::string problem = DemonstrationProblem(d); !problem.empty()) {
    throw UsageError(file.string() + ": the poses of " + topic +
                     " are no demonstration: " + problem);
  }
  return d;
}

}  // namespace

int DemosFromBagCommand(const DemosFromBagOptions& options, std::ostream& out) {
  if (options.bags.size() > 100) {
    throw UsageError("expected at most 100 bags (demo_00 .. demo_99), got " +
                     std::to_string(options.bags.size()));
  }
  // Every bag is read before anything is written.
  std::vector<Demonstration> demonstrations;
  for (const auto& file : options.bags) {
    demonstrations.push_back(DemonstrationFromBag(file, options.topic));
  }
  StagedFolder folder(options.out_dir, IsDemosOutputName);
  for (std::size_t k = 0; k < demonstrations.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "demo_%02zu.csv", k);
    WriteDemonstrationCsv(folder.path() / name, demonstrations[k]);
    out << name << ": " << demonstrations[k].size() << " poses over "
        << demonstrations[k].duration_s() << " s from " << options.bags[k].string() << "\n";
  }
  folder.Publish();
  return kExitSuccess;
}

}  // namespace valvesim
