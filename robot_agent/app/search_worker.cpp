#include "robot_agent/app/search_worker.h"

#include <cassert>

namespace murmur::robot_agent {
namespace {

planning::ExplorationPlanner::Config escapeConfig(const PlanningSection& section) {
  planning::ExplorationPlanner::Config c = section.planner;
  if (section.escape_collision_radius_m > 0.0) c.safe_set.collision_radius_m = section.escape_collision_radius_m;
  if (section.escape_never_closer) c.never_closer_up_to_m = section.planner.safe_set.collision_radius_m;
  return c;
}

}  // namespace

/// What a search reads and changes; one owner at a time (the worker, or its running search).
struct SearchWorker::State {
  planning::ExplorationPlanner planner;
  planning::ExplorationPlanner escape_planner;  ///< the same with escape_collision_radius_m
  planning::ViewLibrary library;
  planning::TravelGraph roadmap;
  planning::OwnEvidence evidence;

  State(const PlanningSection& config, std::uint16_t robot, std::uint16_t incarnation)
      : planner(config.planner),
        escape_planner(escapeConfig(config)),
        library(config.planner.view_library, robot, incarnation),
        roadmap(config.roadmap),
        evidence(config.own_evidence) {}
};

SearchWorker::SearchWorker(const PlanningSection& config, std::uint16_t robot, std::uint16_t incarnation)
    : config_(config), state_(std::make_unique<State>(config, robot, incarnation)) {}

SearchWorker::~SearchWorker() {
  if (running_.valid()) {
    stop_.request_stop();
    running_.wait();
  }
}

Searched SearchWorker::search(State& state, const PlanningSection& config, const planning::GridSnapshot& snapshot,
                              const SearchRequest& request, std::stop_token stop) {
  const bool roadmap = config.roadmap_distance && config.planner.distance_source == planning::DistanceSource::kViewLibrary;
  const planning::PlanRequest plan_request{.start = request.start,
                                           .now_s = request.start_s,
                                           .seed = request.seed,
                                           .outside_frontiers_W = request.outside_frontiers_W,
                                           .must_leave = request.leave,
                                           .evidence = config.confirm_with_own_evidence ? &state.evidence : nullptr,
                                           .graph = roadmap ? &state.roadmap : nullptr,
                                           .stop = stop};
  planning::PlanResult result = state.planner.plan(snapshot, state.library, plan_request);
  if (result.status != planning::PlannerStatus::kNoSafePlan || config.escape_collision_radius_m <= 0.0)
    return {std::move(result), &state.planner.safeSet()};
  planning::PlanResult escape = state.escape_planner.plan(snapshot, state.library, plan_request);
  // One delta for both library updates (same stamp; the second saw the first's changes).
  escape.view_delta.prepend(result.view_delta);
  return {std::move(escape), &state.escape_planner.safeSet(), true};
}

Searched SearchWorker::run(const planning::GridSnapshot& snapshot, const SearchRequest& request) {
  assert(!busy());
  return search(*state_, config_, snapshot, request, {});
}

void SearchWorker::start(std::shared_ptr<const planning::GridSnapshot> snapshot, SearchRequest request) {
  assert(!busy());
  stop_ = std::stop_source();
  // The task owns the state, the snapshot and the request until take(): nothing of this
  // object is reachable from the worker thread.
  running_ = std::async(std::launch::async,
                        [state = std::move(state_), config = config_, snapshot = std::move(snapshot),
                         request = std::move(request), stop = stop_.get_token()]() mutable {
                          Searched searched = search(*state, config, *snapshot, request, stop);
                          return Finished{std::move(searched), std::move(state)};
                        });
}

Searched SearchWorker::take() {
  assert(busy() && running_.valid());
  Finished finished = running_.get();
  state_ = std::move(finished.second);
  applyHeld();
  return std::move(finished.first);
}

void SearchWorker::applyHeld() {
  for (const planning::ViewLibraryDelta& delta : held_views_) state_->library.merge(delta);
  held_views_.clear();
  for (const TeamPlace& p : held_places_) state_->roadmap.addPlace(p.trail, p.order, p.position_W);
  held_places_.clear();
  for (const Eigen::Vector3d& p : held_own_places_) state_->roadmap.addPlace(planning::TravelGraph::kOwnTrail, own_places_++, p);
  held_own_places_.clear();
  std::vector<HeldFrame> frames = std::move(held_frames_);
  held_frames_.clear();
  for (const HeldFrame& f : frames) observe(f.image, f.body_W, f.now_s, f.launch);
}

void SearchWorker::mergeViews(const planning::ViewLibraryDelta& delta) {
  if (busy()) {
    held_views_.push_back(delta);
    return;
  }
  state_->library.merge(delta);
}

void SearchWorker::addPlaces(std::span<const TeamPlace> places) {
  if (busy()) {
    held_places_.insert(held_places_.end(), places.begin(), places.end());
    return;
  }
  for (const TeamPlace& p : places) state_->roadmap.addPlace(p.trail, p.order, p.position_W);
}

void SearchWorker::addOwnPlace(const Eigen::Vector3d& p_W) {
  if (busy()) {
    held_own_places_.push_back(p_W);
    return;
  }
  state_->roadmap.addPlace(planning::TravelGraph::kOwnTrail, own_places_++, p_W);
}

void SearchWorker::observe(const sensor::DepthImage& frame, const Eigen::Vector3d& body_W, double now_s, bool launch) {
  if (!config_.confirm_with_own_evidence) return;
  if (busy()) {
    HeldFrame held{{frame.depth_mm.begin(), frame.depth_mm.end()}, frame, body_W, now_s, launch};
    held.image.depth_mm = held.depth_mm;
    held_frames_.push_back(std::move(held));
    return;
  }
  // The launch site and the body's own volume are free without having been seen (as in the
  // planner's snapshot, PlannerView::carveKnownFree).
  if (launch) state_->evidence.markFree(body_W, config_.start_free_radius_m, now_s);
  state_->evidence.markFree(body_W, config_.trail_free_radius_m, now_s);
  state_->evidence.integrate(frame, now_s);
}

bool SearchWorker::stillConfirmed(const planning::PlanResult& result, double now_s) const {
  assert(!busy());
  if (!config_.confirm_with_own_evidence || result.trajectory.empty()) return true;
  return planning::confirms(state_->evidence, result.trajectory.segments().front(), config_.planner.evidence, now_s,
                            config_.planner.primitives.max_acceleration_mps2);
}

bool SearchWorker::confirmsWayBack(const motion::PolySegment& segment, double now_s) const {
  assert(!busy());
  return !config_.confirm_with_own_evidence ||
         planning::confirmsWayBack(state_->evidence, segment, config_.planner.evidence, now_s);
}

planning::ViewLibrary& SearchWorker::library() {
  assert(!busy());
  return state_->library;
}
const planning::ViewLibrary& SearchWorker::library() const {
  assert(!busy());
  return state_->library;
}
const planning::TravelGraph& SearchWorker::roadmap() const {
  assert(!busy());
  return state_->roadmap;
}
const planning::InformationReward& SearchWorker::information() const {
  assert(!busy());
  return state_->planner.information();
}
void SearchWorker::uncertainCells(const planning::GridSnapshot& snapshot, const planning::ViewPose& pose,
                                  std::vector<std::int64_t>& out) {
  assert(!busy());
  state_->planner.information().uncertainCells(snapshot, pose, out);
}

}  // namespace murmur::robot_agent
