#include "uav_mdp_nav/ros/flight_bag.h"

#include <algorithm>
#include <stdexcept>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Bool.h>

#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/MissionStatus.h"
#include "uav_mdp_nav/Roadmap.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/observation_conversions.h"

namespace uav_mdp_nav
{
namespace
{
void requireFinite(const std::string& bag, const std::string& topic, double time_s, const std::string& field)
{
  if (!field.empty())
  {
    throw std::runtime_error("bag '" + bag + "': message on " + topic + " at t = " + std::to_string(time_s) +
                             " s has a non-finite " + field);
  }
}
}  // namespace

FlightBag readFlightBag(const std::string& path, const FlightBagTopics& topics)
{
  FlightBag out;
  out.path = path;
  rosbag::Bag bag;
  try
  {
    bag.open(path, rosbag::bagmode::Read);
  }
  catch (const rosbag::BagException& e)
  {
    throw std::runtime_error("bag '" + path + "': cannot be opened: " + e.what());
  }
  const std::vector<std::string> wanted = {topics.status,  topics.ground_truth, topics.collision,    topics.odometry,
                                           topics.command, topics.roadmap,      topics.observations, topics.belief};
  rosbag::View view(bag, rosbag::TopicQuery(wanted));
  for (const rosbag::MessageInstance& m : view)
  {
    const std::string& topic = m.getTopic();
    if (topic == topics.status)
    {
      if (auto msg = m.instantiate<uav_mdp_nav::MissionStatus>())
      {
        out.status.push_back({msg->header.stamp.toSec(), static_cast<core::StatusPhase>(msg->phase), msg->current_state,
                              msg->next_state, static_cast<int>(msg->reattachments)});
      }
    }
    else if (topic == topics.ground_truth)
    {
      if (auto msg = m.instantiate<nav_msgs::Odometry>())
      {
        const double t = msg->header.stamp.toSec();
        requireFinite(path, topic, t, firstNonFiniteField(msg->pose.pose));
        requireFinite(path, topic, t, firstNonFiniteField(msg->twist.twist));
        if (t <= out.collision_time_s)
        {
          out.truth.push_back({t, fromMsg(msg->pose.pose), fromMsg(msg->twist.twist)});
        }
      }
    }
    else if (topic == topics.collision)
    {
      auto msg = m.instantiate<std_msgs::Bool>();
      if (msg && msg->data && m.getTime().toSec() < out.collision_time_s)
      {
        out.collision_time_s = m.getTime().toSec();
      }
    }
    else if (topic == topics.odometry)
    {
      if (auto msg = m.instantiate<nav_msgs::Odometry>())
      {
        const double t = msg->header.stamp.toSec();
        requireFinite(path, topic, t, firstNonFiniteField(msg->twist.twist));
        out.odometry.push_back({t, fromMsg(msg->twist.twist)});
      }
    }
    else if (topic == topics.command)
    {
      if (auto msg = m.instantiate<geometry_msgs::Twist>())
      {
        const double t = m.getTime().toSec();
        requireFinite(path, topic, t, firstNonFiniteField(*msg));
        out.commands.push_back({t, fromMsg(*msg)});
      }
    }
    else if (topic == topics.observations)
    {
      if (auto msg = m.instantiate<uav_mdp_nav::MarkerObservationArray>())
      {
        core::TimedObservations frame{msg->header.stamp.toSec(), {}};
        for (const uav_mdp_nav::MarkerObservation& o : msg->observations)
        {
          requireFinite(path, topic, frame.time_s, firstNonFiniteField(o));
          frame.observations.push_back(fromMsg(o));
        }
        out.observations.push_back(frame);
      }
    }
    else if (topic == topics.belief)
    {
      if (auto msg = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>())
      {
        const double t = msg->header.stamp.toSec();
        requireFinite(path, topic, t, firstNonFiniteField(msg->pose.pose));
        out.beliefs.push_back({t, fromMsg(msg->pose.pose), planarCovarianceFromMsg(msg->pose.covariance)});
      }
    }
    else if (topic == topics.roadmap)
    {
      if (auto msg = m.instantiate<uav_mdp_nav::Roadmap>())
      {
        out.roadmap = fromMsg(*msg);
      }
    }
  }
  // The collision may be recorded after poses stamped past it.
  const double collision_s = out.collision_time_s;
  out.truth.erase(std::remove_if(out.truth.begin(), out.truth.end(),
                                 [collision_s](const core::TruthSample& s) { return s.time_s > collision_s; }),
                  out.truth.end());
  return out;
}

}  // namespace uav_mdp_nav
