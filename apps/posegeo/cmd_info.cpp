// posegeo info: what a skeleton and a motion hold.
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/error.hpp"
#include "posegeo/io/bvh.hpp"

namespace posegeo::cli {

namespace {

struct InfoArgs {
  std::string asf, motion;
  double source_fps = 120;
  bool json = false;
};

void run_info(const InfoArgs& a) {
  Json out;
  if (!a.motion.empty() && is_bvh(a.motion)) {
    BvhMotion bvh = read_bvh(a.motion);
    Json names = Json::array();
    for (const auto& j : bvh.joints) names.push_back(j.name);
    const int root_channels = bvh.joints.empty() ? 0 : static_cast<int>(bvh.joints[0].channels.size());
    out["skeleton"] = {{"joints", bvh.num_joints()}, {"bones", bvh.num_joints() - 1},
                       {"dofs", bvh.rotation_dofs()}, {"root_dofs", root_channels},
                       {"length_unit", 1.0}, {"names", names}};
    out["motion"] = {{"frames", bvh.frames()}, {"fps", bvh.fps()}};
  } else {
    MotionSet set(a.asf, a.source_fps);
    const Skeleton& s = set.skeleton(a.motion);
    out["skeleton"] = {{"joints", s.joints()}, {"bones", s.num_bones()}, {"dofs", s.dofs},
                       {"root_dofs", static_cast<int>(s.root.order.size())},
                       {"length_unit", s.length_unit}, {"names", s.joint_names()}};
    if (!a.motion.empty()) {
      const Motion& m = set.motion(a.motion);
      out["motion"] = {{"frames", m.frames()}, {"fps", m.fps}};
    }
  }
  if (a.json) {
    print_json(out);
    return;
  }
  const Json& s = out["skeleton"];
  std::cout << "skeleton: " << s["joints"] << " joints, " << s["bones"] << " bones, " << s["dofs"]
            << " dofs (+" << s["root_dofs"] << " root), length unit " << s["length_unit"] << '\n';
  if (out.contains("motion"))
    std::cout << "motion: " << out["motion"]["frames"] << " frames at " << out["motion"]["fps"] << " Hz\n";
}

}  // namespace

void add_info(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand("info", "Show what a skeleton (and a motion) hold");
  cmd->add_option("--asf", a->asf, "ASF skeleton file (not needed for a BVH motion)");
  cmd->add_option("motion", a->motion, "Motion file (.amc, .amc.gz or .bvh)");
  cmd->add_option("--source-fps", a->source_fps, "Frame rate of AMC files (default 120)");
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->callback([a] {
    if (a->asf.empty() && (a->motion.empty() || !is_bvh(a->motion)) && a->motion.empty())
      throw UsageError("info needs --asf S.asf or a BVH motion");
    run_info(*a);
  });
}

}  // namespace posegeo::cli
