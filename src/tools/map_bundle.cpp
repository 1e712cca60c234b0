// map_bundle: a mission's map, roadmap and marker map, checked together (prepareMapBundle: the files not given are
// generated into a folder keyed on the map's cells and reused), and its start and goal as roadmap states (ids, or
// points snapped to the nearest state of their own free-space region). JSON on stdout; with --print FIELD only that
// field's value (no newline), for roslaunch's <param command="...">. What was generated or snapped, and how far, is
// logged on stderr; errors go to stderr with exit code 1 (bad input, a mismatched file, a goal no path reaches).
// With --map-topic the nodes take the map from that topic when they start: no map file is read, the files given
// pass through (roadmap_builder builds a missing roadmap on the received map and checks a given one), and the markers
// must be given, as they cannot be generated before the map arrives.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/goal_snap.h"
#include "uav_mdp_nav/core/roadmap/map_bundle.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"

namespace
{
using namespace uav_mdp_nav::core;

/// "x,y" or "x,y,theta" (theta_allowed) as numbers; throws std::invalid_argument naming the option.
std::vector<double> parsePoint(const std::string& text, const std::string& option, bool theta_allowed)
{
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    std::size_t used = 0;
    double value = std::nan("");
    try
    {
      value = std::stod(item, &used);
    }
    catch (const std::exception&)
    {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(value))
    {
      throw std::invalid_argument(option + " '" + text + "': '" + item + "' is not a finite number");
    }
    values.push_back(value);
  }
  if (values.size() != 2 && !(theta_allowed && values.size() == 3))
  {
    throw std::invalid_argument(option + " '" + text + "': expected x,y" + (theta_allowed ? " or x,y,theta" : ""));
  }
  return values;
}

/// One end of the mission: a state id as given (id >= 0), or the point snapped; -1 / empty: not asked for.
nlohmann::json resolveEnd(const Roadmap& roadmap, const FreeSpaceRegions& free_space, int id,
                          const std::string& point_text, const std::string& name)
{
  const std::string option = "--" + name + "-xy";
  if (id >= 0 && !point_text.empty())
  {
    throw std::invalid_argument("give --" + name + " or " + option + ", not both");
  }
  if (id >= 0)
  {
    if (!roadmap.hasNode(id))
    {
      throw std::invalid_argument("--" + name + " " + std::to_string(id) + " is not a state of the roadmap");
    }
    const RoadmapNode& node = roadmap.node(id);
    return {{"state", id}, {"x", node.x}, {"y", node.y}, {"distance_m", 0.0}};
  }
  if (point_text.empty())
  {
    return nullptr;
  }
  const std::vector<double> point = parsePoint(point_text, option, name == "goal");
  const GoalSnap snap = snapPointToReachableState(roadmap, free_space, point[0], point[1], name + "_xy");
  if (!snap.error.empty())
  {
    throw std::invalid_argument(snap.error);
  }
  const RoadmapNode& node = roadmap.node(snap.state);
  std::ostringstream text;
  text << name << "_xy (" << point[0] << ", " << point[1] << ") snapped to state " << snap.state << std::fixed
       << std::setprecision(2) << " (" << node.x << ", " << node.y << "), " << snap.distance_m << " m away";
  std::cerr << "map_bundle: " << text.str() << std::endl;
  nlohmann::json end = {{"state", snap.state}, {"x", point[0]},     {"y", point[1]},
                        {"state_x", node.x},   {"state_y", node.y}, {"distance_m", snap.distance_m},
                        {"snap", text.str()}};
  if (point.size() == 3)
  {
    end["theta"] = point[2];
  }
  return end;
}

/// The report with --map-topic: the files as given, start and goal as state ids, a start point as given (no state
/// before the map arrives); a goal point needs the map's free space. @throws std::invalid_argument naming the option.
nlohmann::json topicMapReport(const std::string& map_topic, const std::string& roadmap_path,
                              const std::string& markers_path, int start_id, int goal_id, const std::string& start_xy,
                              const std::string& goal_xy)
{
  const std::string with_topic = "with --map-topic '" + map_topic + "' (the map arrives when the nodes start)";
  if (markers_path.empty())
  {
    throw std::invalid_argument("--markers must be given " + with_topic +
                                ": markers cannot be generated before the map exists (marker_tool --map M.yaml "
                                "--roadmap R.yaml --out M_markers.yaml writes them)");
  }
  if (!goal_xy.empty())
  {
    throw std::invalid_argument("--goal-xy needs a map file " + with_topic +
                                ": give the state id, or send the goal as a pose to the navigate action");
  }
  if (!start_xy.empty() && start_id >= 0)
  {
    throw std::invalid_argument("give --start or --start-xy, not both");
  }
  const std::size_t markers = MarkerMap::loadYaml(markers_path).markers().size();
  nlohmann::json report = {{"map_file", ""},
                           {"map_topic", map_topic},
                           {"roadmap_file", roadmap_path},
                           {"marker_map_file", markers_path},
                           {"roadmap_generated", false},
                           {"markers_generated", false},
                           {"generated_dir", ""},
                           {"roadmap_states", 0},
                           {"markers", markers}};
  report["start"] = nullptr;
  report["goal"] = nullptr;
  // Without a roadmap file, ids of the roadmap roadmap_builder builds on the received map (the nodes check them).
  const Roadmap roadmap = roadmap_path.empty() ? Roadmap() : Roadmap::load(roadmap_path);
  report["roadmap_states"] = roadmap.nodeCount();
  if (!start_xy.empty())
  {
    // Where the simulator and the EKF start; the executive attaches to the nearest state once the map has come.
    const std::vector<double> point = parsePoint(start_xy, "--start-xy", false);
    report["start"] = {{"x", point[0]}, {"y", point[1]}};
  }
  for (const auto& [name, id] : {std::pair<std::string, int>{"start", start_id}, {"goal", goal_id}})
  {
    if (id < 0)
    {
      continue;
    }
    report[name] = {{"state", id}};
    if (roadmap_path.empty())
    {
      continue;
    }
    if (!roadmap.hasNode(id))
    {
      throw std::invalid_argument("--" + name + " " + std::to_string(id) + " is not a state of the roadmap " +
                                  roadmap_path);
    }
    report[name] = {{"state", id}, {"x", roadmap.node(id).x}, {"y", roadmap.node(id).y}, {"distance_m", 0.0}};
  }
  return report;
}

/// The value --print names, as text.
std::string printed(const nlohmann::json& report, const std::string& field)
{
  if (field == "map_file" || field == "roadmap_file" || field == "marker_map_file")
  {
    return report[field].get<std::string>();
  }
  if (field != "start_state" && field != "goal_state" && field != "goal_theta" && field != "start_snap" &&
      field != "goal_snap")
  {
    throw std::invalid_argument("--print " + field +
                                ": not one of map_file, roadmap_file, marker_map_file, start_state, goal_state, "
                                "goal_theta, start_snap, goal_snap");
  }
  const std::string end = field.substr(0, field.find('_'));
  const nlohmann::json& which = report.at(end);
  if (which.is_null())
  {
    throw std::invalid_argument("--print " + field + " needs --" + end + " or --" + end + "-xy");
  }
  if (field == "goal_theta")
  {
    std::ostringstream text;
    text << (which.contains("theta") ? which["theta"].get<double>() : std::nan(""));
    return text.str();
  }
  if (!which.contains("state"))
  {
    throw std::invalid_argument("--print " + field + ": a point has no state before the map arrives (--map-topic)");
  }
  const std::string state = std::to_string(which["state"].get<int>());
  if (field == end + "_snap")
  {
    return which.contains("state_x") ? which["snap"].get<std::string>() : end + " state " + state;
  }
  return state;
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{
      "Check a map with its roadmap and marker map (generating the ones not given), and take the start and goal to "
      "roadmap states."};
  std::string map_path;
  std::string map_topic;
  std::string roadmap_path;
  std::string markers_path;
  std::string start_xy;
  std::string goal_xy;
  std::string print_field;
  int start_id = -1;
  int goal_id = -1;
  double max_start_distance_m = 0.6;
  MapBundleOptions options;
  app.add_option("--map", map_path, "map_server YAML of the map (required unless --map-topic is given)");
  app.add_option("--map-topic", map_topic,
                 "the nodes take the map from this topic: no map is read, the files given pass through, "
                 "--markers is required and start and goal are state ids");
  app.add_option("--roadmap", roadmap_path, "roadmap YAML; empty: generated for the map (and reused)");
  app.add_option("--markers", markers_path, "marker map YAML; empty: generated for the map and roadmap (and reused)");
  app.add_option("--cache-dir", options.cache_dir,
                 "folder of the generated files (default $ROS_HOME/uav_mdp_nav/generated)");
  app.add_option("--nodes", options.prm.node_count, "a generated roadmap's uniform states")->capture_default_str();
  app.add_option("--seed", options.prm.seed, "a generated roadmap's seed")->capture_default_str();
  app.add_option("--footprint-radius", options.footprint_radius_m, "radius of the disc footprint, m")
      ->capture_default_str();
  app.add_option("--start", start_id, "start state id");
  app.add_option("--start-xy", start_xy, "start point x,y: the nearest state of its free-space region");
  app.add_option("--max-start-distance", max_start_distance_m,
                 "a start point farther than this from its state is refused (the executive's attach_radius_m), m")
      ->capture_default_str();
  app.add_option("--goal", goal_id, "goal state id");
  app.add_option("--goal-xy", goal_xy, "goal point x,y[,theta]: the nearest state of its free-space region");
  app.add_option("--print", print_field,
                 "print only this field's value: map_file, roadmap_file, marker_map_file, start_state, goal_state, "
                 "goal_theta (NaN unless --goal-xy has one), start_snap, goal_snap (how the point was snapped)");
  CLI11_PARSE(app, argc, argv);

  try
  {
    if (!(options.footprint_radius_m > 0.0))
    {
      throw std::invalid_argument("--footprint-radius must be positive");
    }
    if (!map_topic.empty())
    {
      const nlohmann::json report =
          topicMapReport(map_topic, roadmap_path, markers_path, start_id, goal_id, start_xy, goal_xy);
      std::cout << (print_field.empty() ? report.dump(2) + "\n" : printed(report, print_field)) << std::flush;
      return 0;
    }
    if (map_path.empty())
    {
      throw std::invalid_argument("--map is required (a map_server YAML), or --map-topic");
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const MapBundle bundle = prepareMapBundle(map_path, roadmap_path, markers_path, options);
    if (bundle.roadmap_generated)
    {
      std::cerr << "map_bundle: generated the roadmap " << bundle.roadmap_file << " (" << bundle.roadmap_states
                << " states)" << std::endl;
    }
    if (bundle.markers_generated)
    {
      std::cerr << "map_bundle: generated the marker map " << bundle.marker_map_file << " (" << bundle.markers
                << " markers)" << std::endl;
    }
    nlohmann::json report = {{"map_file", bundle.map_file},
                             {"roadmap_file", bundle.roadmap_file},
                             {"marker_map_file", bundle.marker_map_file},
                             {"roadmap_generated", bundle.roadmap_generated},
                             {"markers_generated", bundle.markers_generated},
                             {"generated_dir", bundle.generated_dir},
                             {"roadmap_states", bundle.roadmap_states},
                             {"markers", bundle.markers}};
    report["start"] = nullptr;
    report["goal"] = nullptr;
    if (start_id >= 0 || goal_id >= 0 || !start_xy.empty() || !goal_xy.empty())
    {
      const OccupancyMap map = OccupancyMap::loadFromYaml(map_path);
      const Roadmap roadmap = Roadmap::load(bundle.roadmap_file);
      const FreeSpaceRegions free_space(DistanceFieldChecker(map, options.footprint_radius_m));
      report["start"] = resolveEnd(roadmap, free_space, start_id, start_xy, "start");
      report["goal"] = resolveEnd(roadmap, free_space, goal_id, goal_xy, "goal");
      if (!start_xy.empty() && report["start"]["distance_m"].get<double>() > max_start_distance_m)
      {
        std::ostringstream why;
        why << "start_xy (" << start_xy << ") is " << report["start"]["distance_m"].get<double>()
            << " m from its nearest reachable state " << report["start"]["state"].get<int>()
            << ", more than --max-start-distance " << max_start_distance_m
            << " m (the executive's attach_radius_m): start nearer a state";
        throw std::invalid_argument(why.str());
      }
      if (!report["start"].is_null() && !report["goal"].is_null())
      {
        const std::string unreachable = reachabilityProblem(roadmap, free_space, report["start"]["state"].get<int>(),
                                                            report["goal"]["state"].get<int>());
        if (!unreachable.empty())
        {
          throw std::invalid_argument(unreachable);
        }
      }
    }
    if (!print_field.empty())
    {
      std::cout << printed(report, print_field) << std::flush;
      return 0;
    }
    std::cout << report.dump(2) << std::endl;
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "map_bundle: error: " << e.what() << std::endl;
    return 1;
  }
}
