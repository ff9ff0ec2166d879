// The only file that sees Embree.
#include <fednav/core/error.hpp>
#include <fednav/sim/ray_caster.hpp>

#include <embree3/rtcore.h>

#include <limits>

namespace fednav::sim {
namespace {

class EmbreeRayCaster final : public RayCaster {
 public:
  explicit EmbreeRayCaster(const World& world) : world_(world) {
    if (world.triangles.empty()) throw Error("world '" + world.name + "': no geometry to ray-cast");
    // One thread: the simulator is the one that decides about parallelism.
    device_ = rtcNewDevice("threads=1");
    if (device_ == nullptr) throw Error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), world.vertices.size()));
    for (std::size_t i = 0; i < world.vertices.size(); ++i) {
      v[3 * i] = world.vertices[i].x();
      v[3 * i + 1] = world.vertices[i].y();
      v[3 * i + 2] = world.vertices[i].z();
    }
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), world.triangles.size()));
    for (std::size_t i = 0; i < world.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) t[3 * i + k] = world.triangles[i][static_cast<std::size_t>(k)];
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcCommitScene(scene_);
  }
  ~EmbreeRayCaster() override {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeRayCaster(const EmbreeRayCaster&) = delete;
  EmbreeRayCaster& operator=(const EmbreeRayCaster&) = delete;

  std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  double max_range) const override {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(origin.x());
    rh.ray.org_y = static_cast<float>(origin.y());
    rh.ray.org_z = static_cast<float>(origin.z());
    rh.ray.dir_x = static_cast<float>(direction.x());
    rh.ray.dir_y = static_cast<float>(direction.y());
    rh.ray.dir_z = static_cast<float>(direction.z());
    rh.ray.tnear = 1e-4F;
    rh.ray.tfar = static_cast<float>(max_range);
    rh.ray.mask = std::numeric_limits<unsigned>::max();
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    const int face_index = world_.triangle_face[rh.hit.primID];
    const Face& face = world_.faces[static_cast<std::size_t>(face_index)];
    // Refine the distance on the exact plane in double precision (Embree works in float).
    const double denominator = face.normal.dot(direction);
    double distance = rh.ray.tfar;
    if (std::abs(denominator) > 1e-9) {
      const double exact = (face.offset - face.normal.dot(origin)) / denominator;
      if (std::abs(exact - distance) < 1e-3 + 1e-5 * distance) distance = exact;
    }
    RayHit hit;
    hit.distance = distance;
    hit.normal = face.normal;
    hit.face = face_index;
    hit.material = face.material;
    hit.uv = face.uv(origin + distance * direction);
    return hit;
  }

 private:
  const World& world_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace

std::unique_ptr<RayCaster> make_ray_caster(const World& world) { return std::make_unique<EmbreeRayCaster>(world); }

}  // namespace fednav::sim
