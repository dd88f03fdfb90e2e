// posegeo info: what a skeleton and a motion hold.
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/bvh.hpp"

namespace posegeo::cli {

namespace {

struct InfoArgs {
  LoadArgs load;
  std::string motion;
  bool json = false;
};

void run_info(const InfoArgs& a) {
  Json out;
  MotionLoader loader = make_loader(a.load);
  // One model whatever the format: End Sites are joints without dofs.
  const Skeleton& model = loader.model(a.motion);
  out["skeleton"] = {{"joints", model.joints()},
                     {"bones", model.num_bones()},
                     {"dofs", model.dofs},
                     {"root_dofs", static_cast<int>(model.root.order.size())},
                     {"length_unit", model.length_unit},
                     {"format", model.format == ModelFormat::Bvh ? "bvh" : "asf"},
                     {"names", model.joint_names()},
                     // The points of F (each distinct place once): fk's and the viewer's joints.
                     {"points", model.points()},
                     {"point_names", model.point_names()}};
  if (model.format == ModelFormat::Bvh) {
    // The reading of position channels (conventions.md), which other readers differ on.
    Json frame = Json::array();
    for (const BvhFrameJoint& f : model.root.bvh_frame) frame.push_back(f.name);
    out["bvh"] = {{"position_channels", kBvhPositionReading},
                  {"position_tolerance", a.load.position_tolerance},
                  {"ignore_position_channels", a.load.position_channels == "ignore"},
                  {"root", model.root.name},
                  {"frame_joints", frame}};
  }
  if (!a.motion.empty()) {
    const Motion& m = loader.motion(a.motion);
    out["motion"] = {{"frames", m.frames()}, {"fps", m.fps}};
  }
  if (a.json) {
    print_json(out);
    return;
  }
  const Json& s = out["skeleton"];
  std::cout << "skeleton: " << s["joints"] << " joints";
  if (model.points() != model.joints()) std::cout << " (" << s["points"] << " distinct points)";
  std::cout << ", " << s["bones"] << " bones, " << s["dofs"]
            << " dofs (+" << s["root_dofs"] << " root), length unit " << s["length_unit"] << '\n';
  if (out.contains("bvh")) {
    const Json& b = out["bvh"];
    std::cout << "BVH position channels: " << b["position_channels"].get<std::string>()
              << (b["ignore_position_channels"].get<bool>() ? " (ignored: rotations only)" : "") << "; root "
              << b["root"].get<std::string>();
    if (!b["frame_joints"].empty()) {
      std::cout << ", moving in the frame of";
      for (const auto& f : b["frame_joints"]) std::cout << ' ' << f.get<std::string>();
    }
    std::cout << '\n';
  }
  if (out.contains("motion"))
    std::cout << "motion: " << out["motion"]["frames"] << " frames at " << out["motion"]["fps"] << " Hz\n";
}

}  // namespace

void add_info(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand("info", "Show what a skeleton (and a motion) hold");
  add_load_options(cmd, a->load, "Model file, .asf or .bvh (default: the motion's own)");
  cmd->add_option("motion", a->motion, "Motion file (.amc, .amc.gz, .bvh)");
  add_json_option(cmd, a->json);
  cmd->callback([a] {
    if (a->load.asf.empty() && a->motion.empty()) throw UsageError("info needs --asf S.asf or a motion file");
    run_info(*a);
  });
}

}  // namespace posegeo::cli
