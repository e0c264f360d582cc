// Perception mode `none`: an empty map (free inside the world, occupied outside) and no
// moving obstacles. For the straight-line follower and loop tests.
#pragma once

#include <memory>

#include "perception/perception.h"

namespace vigo {

class EmptyWorldMap : public StaticMapView {
 public:
  explicit EmptyWorldMap(const Box3& bounds) : bounds_(bounds) {}
  double resolution() const override { return 0.1; }
  bool isInflatedOccupied(const Vec3& p) const override { return !bounds_.contains(p); }
  bool isOccupied(const Vec3& p) const override { return !bounds_.contains(p); }
  bool isUnknown(const Vec3& p) const override { return bounds_.contains(p); }

 private:
  Box3 bounds_;
};

class NullPerception : public Perception {
 public:
  explicit NullPerception(const Box3& bounds) : map_(bounds) {}
  void processFrame(const PerceptionInput&) override {}
  const StaticMapView& staticMap() const override { return map_; }
  std::vector<DynamicObstacle> dynamicObstacles() const override { return {}; }

 private:
  EmptyWorldMap map_;
};

std::unique_ptr<Perception> makeNullPerception(const Box3& world_bounds);

}  // namespace vigo
