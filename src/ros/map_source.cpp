#include "uav_mdp_nav/ros/map_source.h"

#include <cmath>
#include <stdexcept>

#include <ros/callback_queue.h>

#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
namespace
{
constexpr double kWaitingNotePeriodS = 5.0;
}  // namespace

core::OccupancyMap fromMsg(const nav_msgs::OccupancyGrid& msg, const std::string& source)
{
  const auto& info = msg.info;
  const auto& q = info.origin.orientation;
  if (info.width == 0 || info.height == 0)
  {
    throw core::MapLoadError(source + ": the grid has no cells (width " + std::to_string(info.width) + ", height " +
                             std::to_string(info.height) + ")");
  }
  if (!(info.resolution > 0.0f) || !std::isfinite(info.resolution))
  {
    throw core::MapLoadError(source + ": info.resolution must be positive, got " + std::to_string(info.resolution));
  }
  if (msg.data.size() != static_cast<std::size_t>(info.width) * info.height)
  {
    throw core::MapLoadError(source + ": data holds " + std::to_string(msg.data.size()) + " cells, width x height is " +
                             std::to_string(static_cast<std::size_t>(info.width) * info.height));
  }
  if (std::abs(q.x) > 1e-9 || std::abs(q.y) > 1e-9 || std::abs(q.z) > 1e-9)
  {
    throw core::MapLoadError(source + ": info.origin is rotated; only yaw 0 origins are supported");
  }
  core::OccupancyMap map(static_cast<int>(info.width), static_cast<int>(info.height), info.resolution,
                         info.origin.position.x, info.origin.position.y);
  for (int iy = 0; iy < map.height(); ++iy)
  {
    for (int ix = 0; ix < map.width(); ++ix)
    {
      map.setValue({ix, iy}, msg.data[static_cast<std::size_t>(iy) * info.width + ix]);
    }
  }
  return map;
}

MapSource loadMapSource(ros::NodeHandle& nh, const std::string& map_file, const std::string& map_topic,
                        const std::string& who)
{
  if (!map_file.empty())
  {
    return MapSource{core::OccupancyMap::loadFromYaml(map_file), "file " + map_file, core::readFileBytes(map_file),
                     false};
  }
  if (map_topic.empty())
  {
    throw ParamError(who + ": set 'map_file' (a map_server YAML) or 'map_topic' (a nav_msgs/OccupancyGrid topic)");
  }
  // A queue of its own, so that the wait neither needs the node's spinner nor takes other callbacks.
  ros::CallbackQueue queue;
  ros::NodeHandle queue_nh(nh);
  queue_nh.setCallbackQueue(&queue);
  nav_msgs::OccupancyGrid::ConstPtr grid;
  const boost::function<void(const nav_msgs::OccupancyGrid::ConstPtr&)> keep =
      [&grid](const nav_msgs::OccupancyGrid::ConstPtr& msg) { grid = msg; };
  const ros::Subscriber sub = queue_nh.subscribe<nav_msgs::OccupancyGrid>(map_topic, 1, keep);
  const std::string topic = sub.getTopic();
  ros::WallTime next_note = ros::WallTime::now();
  while (!grid && ros::ok())
  {
    if (ros::WallTime::now() >= next_note)
    {
      ROS_WARN("%s: waiting for the map on %s (nav_msgs/OccupancyGrid: a map_server, a SLAM node, or set map_file)",
               who.c_str(), topic.c_str());
      next_note = ros::WallTime::now() + ros::WallDuration(kWaitingNotePeriodS);
    }
    queue.callAvailable(ros::WallDuration(0.1));
  }
  if (!grid)
  {
    throw std::runtime_error("shut down while waiting for the map on " + topic);
  }
  ROS_INFO("%s: map received on %s (%u x %u cells at %.3f m)", who.c_str(), topic.c_str(), grid->info.width,
           grid->info.height, grid->info.resolution);
  return MapSource{fromMsg(*grid, "topic " + topic), "topic " + topic, std::string(), true};
}

}  // namespace uav_mdp_nav
