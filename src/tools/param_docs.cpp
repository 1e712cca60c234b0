// param_docs: the parameter declarations (core/common/param_fields.h) of every node that has them, as JSON on stdout;
// with --write-docs REPO it rewrites the tables between `<!-- parameters:begin NODE -->` and
// `<!-- parameters:end -->` of REPO/docs/nodes/NODE.md from them, with --check-docs REPO it lists the pages whose
// table differs (exit 1). Errors on stderr with exit code 2.
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"
#include "uav_mdp_nav/ros/bebop_adapter_params.h"
#include "uav_mdp_nav/ros/cmd_vel_watchdog_params.h"
#include "uav_mdp_nav/ros/ekf_localization_params.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"
#include "uav_mdp_nav/ros/aruco_detector_node_params.h"
#include "uav_mdp_nav/ros/mission_visualizer_params.h"
#include "uav_mdp_nav/ros/sim_camera_params.h"
#include "uav_mdp_nav/ros/waypoint_follower_params.h"
#include "uav_mdp_nav/ros/planner_params.h"
#include "uav_mdp_nav/ros/roadmap_builder_params.h"
#include "uav_mdp_nav/ros/switching_controller_params.h"
#include "uav_mdp_nav/ros/unicycle_sim_params.h"

namespace
{
using namespace uav_mdp_nav::core;
using nlohmann::json;

/// Appends the declarations of params (with the node's defaults) to docs.
template <typename Params>
void append(json& docs, const Params& params)
{
  for (const json& doc : fieldDocs(params))
  {
    docs.push_back(doc);
  }
}

/// Per node, the declared fields of the params structs it loads (its own settings among them), with the defaults it
/// starts from.
json nodeDeclarations()
{
  json nodes = json::object();
  append(nodes["switching_controller"], uav_mdp_nav::SwitchingControllerNodeParams{});
  append(nodes["switching_controller"], ControllerParams{});
  append(nodes["ekf_localization"], uav_mdp_nav::EkfNodeParams{});
  append(nodes["ekf_localization"], localizationNodeFilterDefaults());
  append(nodes["aruco_detector"], uav_mdp_nav::ArucoDetectorNodeParams{});
  append(nodes["aruco_detector"], ArucoDetectorParams{});
  append(nodes["waypoint_follower"], uav_mdp_nav::WaypointFollowerParams{});
  append(nodes["unicycle_sim"], uav_mdp_nav::SimNodeParams{});
  append(nodes["unicycle_sim"], uav_mdp_nav::SimCameraParams{});
  append(nodes["unicycle_sim"], SimulatorParams{});
  append(nodes["unicycle_sim"], CameraRendererParams{});
  append(nodes["mdp_planner"], uav_mdp_nav::PlannerNodeParams{});
  append(nodes["mdp_planner"], TransitionEstimatorParams{});
  append(nodes["mdp_planner"], PlannerParams{});
  append(nodes["roadmap_builder"], uav_mdp_nav::RoadmapBuilderParams{});
  append(nodes["roadmap_builder"], PrmParams{});
  append(nodes["mission_visualizer"], uav_mdp_nav::MissionVisualizerParams{});
  append(nodes["mission_visualizer"], TrajectoryDecimatorParams{});
  append(nodes["bebop_adapter"], uav_mdp_nav::BebopAdapterParams{});
  append(nodes["bebop_adapter"], BebopCommandScalingParams{});
  append(nodes["bebop_adapter"], BebopOdometryParams{});
  append(nodes["mission_executive"], uav_mdp_nav::ExecutiveParams{});
  append(nodes["cmd_vel_watchdog"], uav_mdp_nav::CmdVelWatchdogParams{});
  return nodes;
}

/// Pipes and line breaks would break a Markdown table cell.
std::string cell(const std::string& text)
{
  std::string escaped;
  for (char c : text)
  {
    if (c == '|')
    {
      escaped += "\\|";
    }
    else
    {
      escaped += c == '\n' ? ' ' : c;
    }
  }
  return escaped;
}

/// A string as it is (an empty one as "", which a Markdown code span cannot show), anything else as JSON.
std::string defaultText(const json& value)
{
  if (!value.is_string())
  {
    return value.dump();
  }
  const std::string text = value.get<std::string>();
  return text.empty() ? "\"\"" : text;
}

/// The Markdown table of one node's declarations; the planner's says which fields enter the transition estimate.
/// Below it, the fields dynamic_reconfigure may change.
std::string table(const std::string& node, const json& docs)
{
  const bool estimate_column = node == "mdp_planner";
  std::ostringstream out;
  out << "| key | default | unit | valid | meaning |" << (estimate_column ? " in the estimate |" : "") << "\n";
  out << "|---|---|---|---|---|" << (estimate_column ? "---|" : "") << "\n";
  for (const json& doc : docs)
  {
    const std::string unit = doc["unit"].get<std::string>();
    const std::string rule = doc["rule"].get<std::string>();
    const std::string flag = doc["flag"].get<std::string>();
    out << "| `" << doc["key"].get<std::string>() << "` | `" << cell(defaultText(doc["default"])) << "` | "
        << (unit.empty() ? "—" : cell(unit)) << " | " << (rule.empty() ? "—" : cell(rule)) << " | "
        << cell(doc["description"].get<std::string>()) << (flag.empty() ? "" : " (`" + flag + "`)") << " |";
    if (estimate_column)
    {
      out << (doc["estimate"].get<bool>() ? " yes |" : " — |");
    }
    out << "\n";
  }
  std::string reconfigurable;
  for (const json& doc : docs)
  {
    if (doc["reconfigurable"].get<bool>())
    {
      reconfigurable += (reconfigurable.empty() ? "`" : ", `") + doc["key"].get<std::string>() + "`";
    }
  }
  if (!reconfigurable.empty())
  {
    out << "\nAlso changeable while the node runs (`dynamic_reconfigure`, docs/parameters.md): " << reconfigurable
        << ".\n";
  }
  return out.str();
}

/// The page's text with the table between its markers replaced; throws when the page has no such block.
std::string withTable(const std::string& page, const std::string& text, const std::string& node,
                      const std::string& new_table)
{
  const std::string begin = "<!-- parameters:begin " + node + " -->\n";
  const std::string end = "<!-- parameters:end -->";
  const std::size_t from = text.find(begin);
  const std::size_t to = from == std::string::npos ? from : text.find(end, from);
  if (to == std::string::npos)
  {
    throw std::runtime_error(page + ": no '" + begin.substr(0, begin.size() - 1) + "' ... '" + end + "' block");
  }
  return text.substr(0, from + begin.size()) + new_table + text.substr(to);
}

std::string readText(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
  {
    throw std::runtime_error("cannot read '" + path + "'");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Print the parameter declarations of the nodes as JSON, or write / check their docs/nodes tables."};
  std::string write_repo, check_repo;
  app.add_option("--write-docs", write_repo, "rewrite the parameter tables of REPO/docs/nodes/*.md");
  app.add_option("--check-docs", check_repo, "list the REPO/docs/nodes/*.md tables that differ; exit 1 if any");
  CLI11_PARSE(app, argc, argv);
  try
  {
    const json nodes = nodeDeclarations();
    if (write_repo.empty() && check_repo.empty())
    {
      std::cout << nodes.dump(2) << std::endl;
      return 0;
    }
    const std::string repo = write_repo.empty() ? check_repo : write_repo;
    std::vector<std::string> differing;
    for (const auto& [node, docs] : nodes.items())
    {
      const std::string page = repo + "/docs/nodes/" + node + ".md";
      const std::string text = readText(page);
      const std::string generated = withTable(page, text, node, table(node, docs));
      if (generated == text)
      {
        continue;
      }
      differing.push_back(page);
      if (!write_repo.empty())
      {
        std::ofstream(page) << generated;
      }
    }
    for (const std::string& page : differing)
    {
      std::cerr << "param_docs: " << page << ": the parameter table "
                << (write_repo.empty() ? "differs from the declarations (run param_docs --write-docs)" : "rewritten")
                << std::endl;
    }
    return !check_repo.empty() && !differing.empty() ? 1 : 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "param_docs: error: " << e.what() << std::endl;
    return 2;
  }
}
