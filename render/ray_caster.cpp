#include "render/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "opnavsim/constants.hpp"
#include "opnavsim/error.hpp"
#include "opnavsim/random_stream.hpp"
#include "render/reflectance_models.hpp"

namespace opnavsim::render {

using constants::kPi;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Keyed random stream (SplitMix64 finaliser): uniform in [0, 1) from a key. ----
double uniform(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample, std::uint64_t k) {
  const std::uint64_t h =
      splitmix64_mix(splitmix64_mix(splitmix64_mix(splitmix64_mix(seed) ^ pixel) ^ sample) ^ k);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}
// Stream indices of uniform(): 2, 3 draw the Sun-disk point; 4 shuffles the time strata and 5
// jitters the time inside its stratum. The spatial jitter has its own key (SubsampleGrid).
constexpr std::uint64_t kTimeShuffleStream = 4, kTimeJitterStream = 5;

// ---- A body's pose between knots (one knot: a static scene). ----
// Positions are interpolated linearly and rotations along the great circle (the relative
// rotation R_kᵀ R_{k+1} as an angle about a fixed axis, scaled by the fraction of the step).
// Between identical knots the pose is the knot's, bit for bit.
struct PoseTrack {
  std::vector<Eigen::Vector3d> position;  // camera → body centre, camera frame, per knot
  std::vector<Eigen::Matrix3d> R;         // R_cam_body per knot
  std::vector<Eigen::Vector3d> axis;      // per step, body frame
  std::vector<double> angle;              // per step, rad

  int steps() const { return static_cast<int>(position.size()) - 1; }
  void add(const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
    if (!position.empty()) {
      const Eigen::AngleAxisd rel(Eigen::Matrix3d(R.back().transpose() * r));
      const bool still = (R.back().array() == r.array()).all();
      axis.push_back(rel.axis());
      angle.push_back(still ? 0.0 : rel.angle());
    }
    position.push_back(p);
    R.push_back(r);
  }
  // Step index and fraction of normalised time τ ∈ [0, 1].
  void locate(double tau, int* k, double* f) const {
    const int n = steps();
    const double x = tau * n;
    *k = std::clamp(static_cast<int>(x), 0, n - 1);
    *f = x - *k;
  }
  Eigen::Vector3d position_at(int k, double f) const {
    if (steps() == 0) return position[0];
    const auto i = static_cast<std::size_t>(k);
    return position[i] + f * (position[i + 1] - position[i]);
  }
  // The relative rotation of step k at fraction f (identity when the step does not rotate).
  bool rotates(int k) const { return steps() > 0 && angle[static_cast<std::size_t>(k)] != 0.0; }
  Eigen::Matrix3d rotation_at(int k, double f) const {
    const auto i = static_cast<std::size_t>(k);
    if (!rotates(k)) return R[i];
    return R[i] * Eigen::AngleAxisd(f * angle[i], axis[i]).toRotationMatrix();
  }
};

// ---- Geometry kept by the Embree callbacks. ----
struct EllipsoidState {
  Eigen::Vector3d centre;  // camera frame
  Eigen::Matrix3d S;       // camera-frame offset → unit-sphere space: diag(1/radii) R_body_cam
};

// M (x, y, z) written out (as an Eigen product it is an out-of-line call in the per-sample
// path), with the sums in the order Eigen 3.4 takes them for a 3×3 matrix times a vector (rows 0
// and 1 left to right as one SSE pair, row 2 as a reduction, a0 + (a1 + a2)): the same bits.
Eigen::Vector3d times(const Eigen::Matrix3d& M, double x, double y, double z) {
  return {M(0, 0) * x + M(0, 1) * y + M(0, 2) * z, M(1, 0) * x + M(1, 1) * y + M(1, 2) * z,
          M(2, 0) * x + (M(2, 1) * y + M(2, 2) * z)};
}

// Sᵀ S: the outward normal at p is ∝ Sᵀ S (p − c), the gradient of |S (p − c)|².
Eigen::Matrix3d normal_matrix(const Eigen::Matrix3d& S) {
  return S.transpose() * S;
}

struct EllipsoidData {
  const PoseTrack* track = nullptr;
  Eigen::Vector3d inv_radii;
  std::vector<Eigen::Matrix3d> S;  // per knot
  std::vector<Eigen::Matrix3d> M;  // normal_matrix(S) per knot
  double bounding_radius = 0.0;    // largest semi-axis
  EllipsoidState still;            // the state of a static body (one knot)
  bool moving = false;

  EllipsoidData(const PoseTrack& t, const Eigen::Vector3d& radii) : track(&t) {
    inv_radii = radii.cwiseInverse();
    for (const auto& r : t.R) {
      S.push_back(inv_radii.asDiagonal() * r.transpose());
      M.push_back(normal_matrix(S.back()));
    }
    bounding_radius = radii.maxCoeff();
    still = {t.position[0], S[0]};
    moving = t.steps() > 0;
  }
  // The state at normalised time τ: the static state itself, or `scratch` filled.
  const EllipsoidState& at(double tau, EllipsoidState* scratch) const {
    if (!moving) return still;
    int k = 0;
    double f = 0.0;
    track->locate(tau, &k, &f);
    scratch->centre = track->position_at(k, f);
    scratch->S =
        track->rotates(k)
            ? Eigen::Matrix3d(inv_radii.asDiagonal() * track->rotation_at(k, f).transpose())
            : S[static_cast<std::size_t>(k)];
    return *scratch;
  }
  // normal_matrix() of the state at τ (`state`, from at(τ)): the knot's own when the step does
  // not rotate, so a static body gives the same bits with and without time sampling.
  // A reference to a stored matrix, or to `scratch` filled.
  const Eigen::Matrix3d& normal_matrix_at(double tau, const EllipsoidState& state,
                                          Eigen::Matrix3d* scratch) const {
    if (!moving) return M[0];
    int k = 0;
    double f = 0.0;
    track->locate(tau, &k, &f);
    if (!track->rotates(k)) return M[static_cast<std::size_t>(k)];
    *scratch = normal_matrix(state.S);
    return *scratch;
  }
};

// A mesh in the body frame (double), for the double-precision refinement of instanced hits.
struct MeshData {
  std::vector<Eigen::Vector3d> vertices;  // camera frame (static scene) or body frame (instanced)
  std::vector<Eigen::Vector3d> normals;   // same frame
  std::vector<Eigen::Vector3i> triangles;
  double bounding_radius = 0.0;
};

// The intersect context carries the double-precision ray (origin, unit direction, range limit),
// its normalised time and a geometry to ignore (the convex body a shadow ray starts on).
struct RayContext {
  RTCIntersectContext base;
  Eigen::Vector3d org;
  Eigen::Vector3d dir;
  double tmax;
  double tau;
  unsigned skip_geom;
  // Written by the ellipsoid intersector when it accepts a hit: the double-precision range.
  double t_hit;
  unsigned geom_hit;
};

// Smallest root t > tmin of the ray o + t d against the ellipsoid, in double. The quadratic is
// solved in unit-sphere space with the discriminant in Lagrange's form |d'|² − |q'×d'|², which
// keeps its accuracy at grazing rays (the limb) and for distant bodies.
bool intersect_ellipsoid(const EllipsoidState& e, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d, double tmin, double* t_out) {
  const Eigen::Vector3d q = e.S * (o - e.centre);
  const Eigen::Vector3d dd = e.S * d;
  const double dd2 = dd.squaredNorm();
  const double disc = dd2 - q.cross(dd).squaredNorm();  // quarter discriminant
  if (disc < 0.0) return false;
  const double b = q.dot(dd);
  const double c = q.squaredNorm() - 1.0;
  const double sq = std::sqrt(disc);
  const double qq = -(b + std::copysign(sq, b));
  double t0, t1;
  if (qq == 0.0) {
    t0 = t1 = -b / dd2;
  } else {
    t0 = qq / dd2;
    t1 = c / qq;
  }
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tmin) {
    *t_out = t0;
    return true;
  }
  if (t1 > tmin) {
    *t_out = t1;
    return true;
  }
  return false;
}

void ellipsoid_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* e = static_cast<const EllipsoidData*>(args->geometryUserPtr);
  // A cube around the knot's centre with the largest semi-axis, padded for the float conversion;
  // between knots the centre moves linearly, so Embree's interpolated boxes still contain it.
  const Eigen::Vector3d& c = e->track->position[args->timeStep];
  const double r = e->bounding_radius;
  const double pad = r * 1e-4 + c.norm() * 1e-6;
  RTCBounds* b = args->bounds_o;
  b->lower_x = static_cast<float>(c.x() - r - pad);
  b->lower_y = static_cast<float>(c.y() - r - pad);
  b->lower_z = static_cast<float>(c.z() - r - pad);
  b->upper_x = static_cast<float>(c.x() + r + pad);
  b->upper_y = static_cast<float>(c.y() + r + pad);
  b->upper_z = static_cast<float>(c.z() + r + pad);
}

void ellipsoid_intersect(const RTCIntersectFunctionNArguments* args) {
  // rtcIntersect1 only: N == 1.
  if (args->N != 1 || args->valid[0] == 0) return;
  const auto* e = static_cast<const EllipsoidData*>(args->geometryUserPtr);
  auto* ctx = reinterpret_cast<RayContext*>(args->context);
  auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  if (ctx->skip_geom == args->geomID) return;
  double t = 0.0;
  EllipsoidState scratch;
  if (!intersect_ellipsoid(e->at(ctx->tau, &scratch), ctx->org, ctx->dir, 0.0, &t)) return;
  if (t > ctx->tmax) return;
  const float tf = static_cast<float>(t);
  if (!(tf <= rh->ray.tfar)) return;
  rh->ray.tfar = tf;
  ctx->t_hit = t;
  ctx->geom_hit = args->geomID;
  // The shading normal is computed in double from the hit (Impl::trace); Embree needs none.
  rh->hit.Ng_x = rh->hit.Ng_y = rh->hit.Ng_z = 0.0f;
  rh->hit.u = 0.0f;
  rh->hit.v = 0.0f;
  rh->hit.primID = args->primID;
  rh->hit.geomID = args->geomID;
  rh->hit.instID[0] = args->context->instID[0];
}

void ellipsoid_occluded(const RTCOccludedFunctionNArguments* args) {
  if (args->N != 1 || args->valid[0] == 0) return;
  const auto* e = static_cast<const EllipsoidData*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const RayContext*>(args->context);
  auto* ray = reinterpret_cast<RTCRay*>(args->ray);
  if (ctx->skip_geom == args->geomID) return;
  double t = 0.0;
  EllipsoidState scratch;
  if (!intersect_ellipsoid(e->at(ctx->tau, &scratch), ctx->org, ctx->dir, 0.0, &t)) return;
  if (t > ctx->tmax) return;
  ray->tfar = -std::numeric_limits<float>::infinity();
}

void embree_error(void* user, RTCError code, const char* message) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
          (message != nullptr ? message : "");
}

RTCRayHit make_rayhit(const Eigen::Vector3d& org, const Eigen::Vector3d& dir, double tmax,
                      double tau) {
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(org.x());
  rh.ray.org_y = static_cast<float>(org.y());
  rh.ray.org_z = static_cast<float>(org.z());
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = tmax == kInf ? std::numeric_limits<float>::infinity() : static_cast<float>(tmax);
  rh.ray.time = static_cast<float>(tau);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

RayContext make_context(const Eigen::Vector3d& org, const Eigen::Vector3d& dir, double tmax,
                        double tau, unsigned skip) {
  RayContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.org = org;
  ctx.dir = dir;
  ctx.tmax = tmax;
  ctx.tau = tau;
  ctx.skip_geom = skip;
  ctx.t_hit = kInf;
  ctx.geom_hit = RTC_INVALID_GEOMETRY_ID;
  return ctx;
}

// How a body's reflectance is evaluated per sample. Lambert and Lommel-Seeliger read only the
// cosines (their derivatives, which read the angles, are never asked for while rendering) and
// are called directly through their inline lit_value(); every other model gets the full
// photometric geometry, angles included, through the virtual interface.
struct BodyShading {
  const LambertReflectance* lambert = nullptr;
  const LommelSeeligerReflectance* lommel_seeliger = nullptr;
  const HapkeReflectance* hapke = nullptr;
  explicit BodyShading(const ReflectanceModel& model)
      : lambert(dynamic_cast<const LambertReflectance*>(&model)),
        lommel_seeliger(dynamic_cast<const LommelSeeligerReflectance*>(&model)),
        hapke(dynamic_cast<const HapkeReflectance*>(&model)) {}
};

void check_pose(const std::string& who, const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
  if (!p.allFinite() || !r.allFinite()) throw InputError(who + " has a non-finite pose");
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 || r.determinant() < 0.0) {
    throw InputError(who + ": R_cam_body is not a rotation");
  }
}

}  // namespace

void RenderOptions::validate() const {
  if (samples_per_axis < 1 || samples_per_axis > 64) {
    throw InputError("render: samples_per_axis must be in [1, 64], got " +
                     std::to_string(samples_per_axis));
  }
  if (tile_size < 1) throw InputError("render: tile_size must be positive");
  if (roi.width < 0 || roi.height < 0) throw InputError("render: negative region of interest");
}

void Scene::validate() const {
  if (!sun.position_cam_m.allFinite() || !(sun.position_cam_m.norm() > 0.0)) {
    throw InputError("scene: the Sun's position must be finite and away from the camera");
  }
  if (!(sun.radius_m > 0.0)) throw InputError("scene: the Sun's radius must be positive");
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const Body& b = bodies[k];
    const std::string who = "scene: body " + std::to_string(k) + " '" + b.name + "'";
    if (!b.reflectance) throw InputError(who + " has no reflectance model");
    check_pose(who, b.position_cam_m, b.R_cam_body);
    if (const auto* e = std::get_if<Ellipsoid>(&b.shape)) {
      if (!(e->radii_m.minCoeff() > 0.0) || !e->radii_m.allFinite()) {
        throw InputError(who + ": ellipsoid radii must be positive");
      }
      const Eigen::Vector3d p = b.R_cam_body.transpose() * (-b.position_cam_m);
      if (p.cwiseQuotient(e->radii_m).squaredNorm() <= 1.0) {
        throw InputError(who + ": the camera is inside the ellipsoid");
      }
    } else {
      const auto& mesh = std::get<std::shared_ptr<const TriangleMesh>>(b.shape);
      if (!mesh || mesh->triangles.empty()) throw InputError(who + ": empty mesh");
      if (mesh->vertex_normals.size() != mesh->vertices_m.size()) {
        throw InputError(who + ": mesh needs one normal per vertex");
      }
    }
  }
}

struct RayCaster::Impl {
  Scene scene;
  Radiometry radiometry;
  BandConstants band;
  RTCDevice device = nullptr;
  std::string last_error;
  std::vector<BodyShading> shading;  // by body index

  // One Embree scene with the bodies' poses over the frame (one knot: static).
  struct Geometry {
    RTCScene rtc = nullptr;
    std::vector<PoseTrack> tracks;                           // by body index
    PoseTrack sun;                                           // the Sun's position (R unused)
    std::vector<std::unique_ptr<EllipsoidData>> ellipsoids;  // by body index (null for meshes)
    std::vector<const MeshData*> meshes;                     // by body index (null: ellipsoids)
    bool instanced = false;  // meshes are body-frame instances (time-sampled geometry)
    Geometry() = default;
    Geometry(const Geometry&) = delete;
    Geometry& operator=(const Geometry&) = delete;
    ~Geometry() {
      if (rtc != nullptr) rtcReleaseScene(rtc);
    }
    Eigen::Vector3d sun_at(double tau) const {
      if (sun.steps() == 0) return sun.position[0];
      int k = 0;
      double f = 0.0;
      sun.locate(tau, &k, &f);
      return sun.position_at(k, f);
    }
  };
  Geometry still;                                       // the scene as constructed
  std::vector<std::unique_ptr<MeshData>> still_meshes;  // camera frame, by body index
  // Body-frame meshes and their Embree scenes for instancing, built on first use.
  mutable std::mutex instance_mutex;
  mutable std::vector<std::unique_ptr<MeshData>> body_meshes;
  mutable std::vector<RTCScene> body_mesh_scenes;

  ~Impl() {
    for (RTCScene s : body_mesh_scenes)
      if (s != nullptr) rtcReleaseScene(s);
    if (still.rtc != nullptr) rtcReleaseScene(still.rtc);
    still.rtc = nullptr;
    if (device != nullptr) rtcReleaseDevice(device);
  }

  void check(const char* what) const {
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE || !last_error.empty()) {
      throw std::runtime_error(std::string("render: ") + what + ": " + last_error);
    }
  }

  // A triangle geometry with `slots` identical vertex buffers (float) from double vertices.
  RTCGeometry triangle_geometry(const MeshData& data, const std::string& name) const {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), data.vertices.size()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                data.triangles.size()));
    if (vb == nullptr || ib == nullptr) {
      rtcReleaseGeometry(g);
      check("allocating mesh buffers");
      throw std::runtime_error("render: allocating mesh buffers failed");
    }
    for (std::size_t v = 0; v < data.vertices.size(); ++v) {
      for (int c = 0; c < 3; ++c)
        vb[3 * v + static_cast<std::size_t>(c)] = static_cast<float>(data.vertices[v][c]);
    }
    const auto nv = static_cast<int>(data.vertices.size());
    for (std::size_t t = 0; t < data.triangles.size(); ++t) {
      for (int c = 0; c < 3; ++c) {
        const int index = data.triangles[t][c];
        if (index < 0 || index >= nv) {
          rtcReleaseGeometry(g);
          throw InputError("scene: body '" + name + "': triangle index out of range");
        }
        ib[3 * t + static_cast<std::size_t>(c)] = static_cast<unsigned>(index);
      }
    }
    rtcCommitGeometry(g);
    return g;
  }

  void attach_ellipsoid(Geometry& geo, std::size_t k, const Ellipsoid& e) const {
    auto data = std::make_unique<EllipsoidData>(geo.tracks[k], e.radii_m);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    const auto knots = static_cast<unsigned>(geo.tracks[k].position.size());
    if (knots > 1) rtcSetGeometryTimeStepCount(g, knots);  // static: Embree's plain BVH
    rtcSetGeometryUserData(g, data.get());
    rtcSetGeometryBoundsFunction(g, ellipsoid_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, ellipsoid_intersect);
    rtcSetGeometryOccludedFunction(g, ellipsoid_occluded);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(geo.rtc, g, static_cast<unsigned>(k));
    rtcReleaseGeometry(g);
    geo.ellipsoids[k] = std::move(data);
  }

  void build() {
    device = rtcNewDevice(nullptr);
    if (device == nullptr) throw std::runtime_error("render: cannot create the Embree device");
    rtcSetDeviceErrorFunction(device, embree_error, &last_error);
    const std::size_t n = scene.bodies.size();
    for (const Body& b : scene.bodies)
      shading.emplace_back(*b.reflectance);
    body_meshes.resize(n);
    body_mesh_scenes.assign(n, nullptr);
    still_meshes.resize(n);
    still.rtc = rtcNewScene(device);
    rtcSetSceneBuildQuality(still.rtc, RTC_BUILD_QUALITY_HIGH);
    still.tracks.resize(n);
    still.ellipsoids.resize(n);
    still.meshes.assign(n, nullptr);
    still.sun.add(scene.sun.position_cam_m, Eigen::Matrix3d::Identity());
    for (std::size_t k = 0; k < n; ++k) {
      const Body& body = scene.bodies[k];
      still.tracks[k].add(body.position_cam_m, body.R_cam_body);
      if (const auto* e = std::get_if<Ellipsoid>(&body.shape)) {
        attach_ellipsoid(still, k, *e);
      } else {
        // Camera-centred vertices: single precision stays accurate near the camera.
        const auto& mesh = *std::get<std::shared_ptr<const TriangleMesh>>(body.shape);
        auto data = std::make_unique<MeshData>();
        data->triangles = mesh.triangles;
        data->bounding_radius = mesh.bounding_radius_m();
        data->vertices.reserve(mesh.vertices_m.size());
        for (const auto& v : mesh.vertices_m)
          data->vertices.push_back(body.position_cam_m + body.R_cam_body * v);
        for (const auto& nv : mesh.vertex_normals)
          data->normals.push_back(body.R_cam_body * nv);
        RTCGeometry g = triangle_geometry(*data, body.name);
        rtcAttachGeometryByID(still.rtc, g, static_cast<unsigned>(k));
        rtcReleaseGeometry(g);
        still.meshes[k] = data.get();
        still_meshes[k] = std::move(data);
      }
    }
    rtcCommitScene(still.rtc);
    check("building the scene");
  }

  // The body-frame Embree scene of mesh body k (built once, on first use).
  RTCScene body_mesh_scene(std::size_t k) const {
    std::lock_guard<std::mutex> lock(instance_mutex);
    if (body_mesh_scenes[k] != nullptr) return body_mesh_scenes[k];
    const Body& body = scene.bodies[k];
    const auto& mesh = *std::get<std::shared_ptr<const TriangleMesh>>(body.shape);
    auto data = std::make_unique<MeshData>();
    data->triangles = mesh.triangles;
    data->bounding_radius = mesh.bounding_radius_m();
    data->vertices = mesh.vertices_m;
    data->normals = mesh.vertex_normals;
    RTCScene s = rtcNewScene(device);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = triangle_geometry(*data, body.name);
    rtcAttachGeometryByID(s, g, 0);
    rtcReleaseGeometry(g);
    rtcCommitScene(s);
    check("building a body-frame mesh");
    body_meshes[k] = std::move(data);
    body_mesh_scenes[k] = s;
    return s;
  }

  // The geometry over a frame from the poses at the knots (≥ 2). Ellipsoids are user geometry
  // with one time step per knot; meshes are instances of their body-frame scene with one
  // transform per knot (Embree interpolates them as this file does: linear translation,
  // great-circle rotation). Nothing is rebuilt per time sample.
  std::unique_ptr<Geometry> build_motion(const std::vector<ScenePoses>& knots) const {
    auto geo = std::make_unique<Geometry>();
    const std::size_t n = scene.bodies.size();
    geo->instanced = true;
    geo->tracks.resize(n);
    geo->ellipsoids.resize(n);
    geo->meshes.assign(n, nullptr);
    for (const ScenePoses& p : knots) {
      geo->sun.add(p.sun_position_cam_m, Eigen::Matrix3d::Identity());
      for (std::size_t k = 0; k < n; ++k)
        geo->tracks[k].add(p.bodies[k].position_cam_m, p.bodies[k].R_cam_body);
    }
    geo->rtc = rtcNewScene(device);
    for (std::size_t k = 0; k < n; ++k) {
      const Body& body = scene.bodies[k];
      if (const auto* e = std::get_if<Ellipsoid>(&body.shape)) {
        attach_ellipsoid(*geo, k, *e);
        continue;
      }
      RTCScene child = body_mesh_scene(k);
      geo->meshes[k] = body_meshes[k].get();
      RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(inst, child);
      rtcSetGeometryTimeStepCount(inst, static_cast<unsigned>(knots.size()));
      Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
      for (std::size_t s = 0; s < knots.size(); ++s) {
        const PoseTrack& t = geo->tracks[k];
        Eigen::Quaterniond q(t.R[s]);
        // Consecutive quaternions in the same hemisphere, so that Embree's slerp takes the short
        // way, as PoseTrack does.
        if (s > 0 && q.dot(previous) < 0.0) q.coeffs() = -q.coeffs();
        previous = q;
        RTCQuaternionDecomposition qd;
        rtcInitQuaternionDecomposition(&qd);
        rtcQuaternionDecompositionSetQuaternion(
            &qd, static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
            static_cast<float>(q.z()));
        rtcQuaternionDecompositionSetTranslation(&qd, static_cast<float>(t.position[s].x()),
                                                 static_cast<float>(t.position[s].y()),
                                                 static_cast<float>(t.position[s].z()));
        rtcSetGeometryTransformQuaternion(inst, static_cast<unsigned>(s), &qd);
      }
      rtcCommitGeometry(inst);
      rtcAttachGeometryByID(geo->rtc, inst, static_cast<unsigned>(k));
      rtcReleaseGeometry(inst);
    }
    rtcCommitScene(geo->rtc);
    check("building the time-sampled scene");
    return geo;
  }

  // A shaded surface hit, in double precision.
  struct Hit {
    int body = -1;
    double t = kInf;
    Eigen::Vector3d point;
    Eigen::Vector3d normal;      // for shading (smooth on meshes)
    Eigen::Vector3d geo_normal;  // geometric
  };

  // What Embree reports for a primary ray (the first half of trace()).
  struct PrimaryHit {
    unsigned id = RTC_INVALID_GEOMETRY_ID;  // the body's index; invalid for a miss
    unsigned prim = 0;
    float u = 0.0f, v = 0.0f, tfar = 0.0f;
    double t_hit = kInf;  // the ellipsoid intersector's double-precision range …
    unsigned geom_hit = RTC_INVALID_GEOMETRY_ID;  // … and the geometry it belongs to
  };
  PrimaryHit cast(const Geometry& geo, const Eigen::Vector3d& dir, double tau) const {
    const Eigen::Vector3d org = Eigen::Vector3d::Zero();
    RayContext ctx = make_context(org, dir, kInf, tau, RTC_INVALID_GEOMETRY_ID);
    RTCRayHit rh = make_rayhit(org, dir, kInf, tau);
    rtcIntersect1(geo.rtc, &ctx.base, &rh);
    PrimaryHit p;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return p;
    // An instance hit names the body in instID (the child's geometry is 0).
    p.id = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
    p.prim = rh.hit.primID;
    p.u = rh.hit.u;
    p.v = rh.hit.v;
    p.tfar = rh.ray.tfar;
    p.t_hit = ctx.t_hit;
    p.geom_hit = ctx.geom_hit;
    return p;
  }

  bool trace(const Geometry& geo, const Eigen::Vector3d& dir, double tau, Hit* hit) const {
    const PrimaryHit p = cast(geo, dir, tau);
    return p.id != RTC_INVALID_GEOMETRY_ID && resolve(geo, dir, tau, p, hit);
  }

  // The second half of trace(): the double-precision surface point and normals of a hit.
  bool resolve(const Geometry& geo, const Eigen::Vector3d& dir, double tau, const PrimaryHit& p,
               Hit* hit) const {
    const Eigen::Vector3d org = Eigen::Vector3d::Zero();
    const unsigned id = p.id;
    const auto k = static_cast<std::size_t>(id);
    hit->body = static_cast<int>(k);
    if (const EllipsoidData* ed = geo.ellipsoids[k].get()) {
      EllipsoidState scratch;
      const EllipsoidState& e = ed->at(tau, &scratch);
      // The intersector's double-precision range for the accepted hit.
      double t = p.t_hit;
      if (p.geom_hit != id && !intersect_ellipsoid(e, org, dir, 0.0, &t)) return false;
      hit->t = t;
      hit->point = t * dir;
      // Outward normal ∝ Sᵀ S (p − c) (normal_matrix()), evaluated into a temporary: as a lazy
      // expression Eigen would recompute the product for every coefficient of the norm.
      Eigen::Matrix3d m_scratch;
      const Eigen::Vector3d d = hit->point - e.centre;
      const Eigen::Vector3d n =
          times(ed->normal_matrix_at(tau, e, &m_scratch), d.x(), d.y(), d.z());
      hit->normal = n * (1.0 / n.norm());
      hit->geo_normal = hit->normal;
      return true;
    }
    const MeshData& m = *geo.meshes[k];
    const Eigen::Vector3i tri = m.triangles[p.prim];
    const auto ia = static_cast<std::size_t>(tri[0]), ib = static_cast<std::size_t>(tri[1]),
               ic = static_cast<std::size_t>(tri[2]);
    Eigen::Vector3d a = m.vertices[ia], b = m.vertices[ib], c = m.vertices[ic];
    Eigen::Vector3d na = m.normals[ia], nb = m.normals[ib], nc = m.normals[ic];
    if (geo.instanced) {
      // Body frame → camera frame with the pose at this ray's time.
      const PoseTrack& track = geo.tracks[k];
      int step = 0;
      double f = 0.0;
      track.locate(tau, &step, &f);
      const Eigen::Vector3d pos = track.position_at(step, f);
      const Eigen::Matrix3d r = track.rotation_at(step, f);
      a = pos + r * a, b = pos + r * b, c = pos + r * c;
      na = r * na, nb = r * nb, nc = r * nc;
    }
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double denom = n.dot(dir);
    double t = static_cast<double>(p.tfar);
    if (denom != 0.0) t = n.dot(a - org) / denom;  // the hit on the triangle's double plane
    if (!(t > 0.0)) t = static_cast<double>(p.tfar);
    n.normalize();
    if (n.dot(dir) > 0.0) n = -n;
    hit->t = t;
    hit->point = org + t * dir;
    hit->geo_normal = n;
    if (scene.bodies[k].smooth_normals) {
      const double u = static_cast<double>(p.u), v = static_cast<double>(p.v);
      Eigen::Vector3d sn = (1.0 - u - v) * na + u * nb + v * nc;
      sn.normalize();
      if (sn.dot(n) < 0.0) sn = -sn;
      hit->normal = sn;
    } else {
      hit->normal = n;
    }
    return true;
  }

  struct ShadowRay {
    Eigen::Vector3d org, dir;
    double dist;
    unsigned skip;
  };
  // The direction and distance from a hit to the Sun's centre (shared by shade() and the
  // benchmark's ray record, so both cast the same shadow rays).
  struct SunLine {
    Eigen::Vector3d sun;  // Sun centre, camera frame
    Eigen::Vector3d s;    // unit hit → Sun centre
    double dist;          // hit → Sun centre, m
    double inv_dist;
  };
  SunLine sun_line(const Geometry& geo, const Hit& hit, double tau) const {
    SunLine l;
    l.sun = geo.sun_at(tau);
    const Eigen::Vector3d to_sun = l.sun - hit.point;
    l.dist = to_sun.norm();
    l.inv_dist = 1.0 / l.dist;
    l.s = to_sun * l.inv_dist;
    return l;
  }
  // The shadow ray of a hit towards the Sun's centre, or a disk point (xi1, xi2) for a finite
  // disk.
  ShadowRay shadow_ray(const Geometry& geo, const Hit& hit, const SunLine& line, double xi1,
                       double xi2) const {
    const auto k = static_cast<std::size_t>(hit.body);
    Eigen::Vector3d org = hit.point;
    unsigned skip = RTC_INVALID_GEOMETRY_ID;
    if (geo.ellipsoids[k]) {
      skip = static_cast<unsigned>(k);  // a convex body cannot shadow its own lit side
      // From the hit itself to the Sun's centre: the shading's own line.
      if (!scene.sun.finite_disk) return {org, line.s, line.dist, skip};
    } else {
      // A few float ulps of the camera-centred position (Embree's precision there), plus a
      // part-per-million of the body: clears the surface without skipping nearby occluders.
      const double eps = 4e-7 * hit.point.norm() + 1e-6 * geo.meshes[k]->bounding_radius;
      org += eps * hit.geo_normal;
    }
    const Eigen::Vector3d target = sun_target(line.sun, line.s, xi1, xi2);
    const Eigen::Vector3d to = target - org;
    const double dist = to.norm();
    return {org, to / dist, dist, skip};
  }
  bool occluded(const Geometry& geo, const ShadowRay& s, double tau) const {
    RayContext ctx = make_context(s.org, s.dir, s.dist, tau, s.skip);
    RTCRay ray = make_rayhit(s.org, s.dir, s.dist, tau).ray;
    rtcOccluded1(geo.rtc, &ctx.base, &ray);
    return ray.tfar < 0.0f;
  }
  // The Sun point a shadow ray aims at: the centre, or a point uniform on the disk.
  Eigen::Vector3d sun_target(const Eigen::Vector3d& sun, const Eigen::Vector3d& s, double xi1,
                             double xi2) const {
    Eigen::Vector3d target = sun;
    if (scene.sun.finite_disk) {
      const Eigen::Vector3d b1 = s.unitOrthogonal();
      const Eigen::Vector3d b2 = s.cross(b1);
      const double rho = scene.sun.radius_m * std::sqrt(xi1);
      const double phi = 2.0 * kPi * xi2;
      target += rho * (std::cos(phi) * b1 + std::sin(phi) * b2);
    }
    return target;
  }

  // Shading of a hit seen along `dir` at normalised time τ, in two steps around the shadow ray.
  // lit(): the line to the Sun's centre and the cosines; false where the point is unlit or seen
  // edge-on (r = 0, no shadow ray).
  bool lit(const Geometry& geo, const Hit& hit, const Eigen::Vector3d& dir, double tau,
           SunLine* line, double* cos_i, double* cos_e) const {
    *line = sun_line(geo, hit, tau);
    *cos_i = std::clamp(hit.normal.dot(line->s), -1.0, 1.0);
    *cos_e = std::clamp(-hit.normal.dot(dir), -1.0, 1.0);
    return *cos_i > 0.0 && *cos_e > 0.0;
  }
  // reflected(): for a lit, unshadowed point, r (1 AU/d)², sr⁻¹: the band constants (radiance
  // W m⁻² sr⁻¹ = this × E_band(1 AU); e⁻ s⁻¹ m⁻² sr⁻¹ = this × Φ_band(1 AU)) are applied once per
  // pixel.
  double reflected(const Geometry& geo, const Hit& hit, const Eigen::Vector3d& dir, double tau,
                   const SunLine& line, double cos_i, double cos_e) const {
    const Eigen::Vector3d& s = line.s;
    const auto k = static_cast<std::size_t>(hit.body);
    const Body& body = scene.bodies[k];
    double albedo_scale = 1.0;
    if (body.albedo_map) {
      const PoseTrack& track = geo.tracks[k];
      int step = 0;
      double f = 0.0;
      if (track.steps() > 0) track.locate(tau, &step, &f);
      albedo_scale = body.albedo_map->sample(track.rotation_at(step, f).transpose() *
                                             (hit.point - track.position_at(step, f)));
    }
    const BodyShading& how = shading[k];
    double r = 0.0;
    if (how.lommel_seeliger != nullptr) {
      r = how.lommel_seeliger->lit_value(cos_i, cos_e, albedo_scale);
    } else if (how.lambert != nullptr) {
      r = how.lambert->lit_value(cos_i, albedo_scale);
    } else if (how.hapke != nullptr) {
      r = how.hapke->lit_value(cos_i, cos_e, std::clamp(-s.dot(dir), -1.0, 1.0), albedo_scale);
    } else {
      PhotometricGeometry g;  // all three vectors are already unit
      g.normal = hit.normal;
      g.to_sun = s;
      g.to_observer = -dir;
      g.cos_i = cos_i;
      g.cos_e = cos_e;
      g.cos_g = std::clamp(-s.dot(dir), -1.0, 1.0);
      g.i = std::acos(g.cos_i);
      g.e = std::acos(g.cos_e);
      g.g = std::acos(g.cos_g);
      r = body.reflectance->reflectance(g, albedo_scale);
    }
    const double q = kAstronomicalUnit_m * line.inv_dist;
    return r * (q * q);  // × SolarSpectrum::distance_scale(d_sun)
  }

  // Per sub-sample time within the pixel's exposure window: none for a static render.
  struct TimeSampler {
    bool active = false;
    std::uint64_t seed = 0;
    bool jitter = true;
    int samples = 1;  // n²
    double span_start = 0.0, inv_span = 0.0;
  };

  RenderResult render(const Geometry& geo, const CameraModel& camera, const RenderOptions& options,
                      const ExposureSampling* exposure) const;
};

RayCaster::RayCaster(Scene scene, Radiometry radiometry) : impl_(std::make_unique<Impl>()) {
  scene.validate();
  if (!(radiometry.optics.aperture_diameter_m > 0.0) ||
      !(radiometry.optics.transmission >= 0.0 && radiometry.optics.transmission <= 1.0)) {
    throw InputError("radiometry: aperture must be positive and transmission in [0, 1]");
  }
  impl_->scene = std::move(scene);
  impl_->radiometry = std::move(radiometry);
  impl_->band = band_constants(impl_->radiometry.sun, impl_->radiometry.passband);
  impl_->build();
}

RayCaster::~RayCaster() = default;

const Scene& RayCaster::scene() const {
  return impl_->scene;
}
const Radiometry& RayCaster::radiometry() const {
  return impl_->radiometry;
}
const BandConstants& RayCaster::band() const {
  return impl_->band;
}

namespace {
cv::Rect effective_roi(const CameraModel& camera, const RenderOptions& options) {
  const cv::Rect image(0, 0, camera.width(), camera.height());
  if (options.roi.area() == 0) return image;
  const cv::Rect roi = options.roi & image;
  if (roi != options.roi) throw InputError("render: region of interest outside the image");
  return roi;
}

// The per-pixel part of the spatial jitter key, splitmix64_mix(splitmix64_mix(seed) ^ pixel),
// hoisted out of the sub-sample loop (SubsampleGrid::offset() finishes it with the sub-sample
// index).
std::uint64_t pixel_jitter_key(const RenderOptions& o, std::uint64_t pixel_key) {
  return splitmix64_mix(splitmix64_mix(o.seed) ^ pixel_key);
}

// Sub-sample offsets in pixels from the pixel centre, in (−0.5, 0.5)², of a render's N×N grid.
struct SubsampleGrid {
  int n;
  bool jitter;
  double inv_n;
  explicit SubsampleGrid(const RenderOptions& o)
      : n(o.samples_per_axis), jitter(o.jitter), inv_n(1.0 / o.samples_per_axis) {}
  Eigen::Vector2d offset(std::uint64_t pixel_jitter, int i, int j) const {
    double a = 0.5, b = 0.5;
    if (jitter) {
      // One 64-bit draw gives both coordinates (32 bits each: 2e-10 px resolution); the halves
      // go through int64 (exact, < 2³²), the cheap signed conversion.
      const std::uint64_t h = splitmix64_mix(pixel_jitter ^ static_cast<std::uint64_t>(j * n + i));
      a = (static_cast<double>(static_cast<std::int64_t>(h >> 32)) + 0.5) * 0x1.0p-32;
      b = (static_cast<double>(static_cast<std::int64_t>(h & 0xffffffffULL)) + 0.5) * 0x1.0p-32;
    }
    return {(i + a) * inv_n - 0.5, (j + b) * inv_n - 0.5};
  }
};

// Pixel → unit direction for a camera without distortion: CameraModel::ray's formula with the
// divisions replaced by multiplications with reciprocals (directions agree to a few ulps). The
// renderer's hot loop and the benchmark's ray record both use it, so they cast the same rays.
struct RayGenerator {
  const CameraModel* camera;
  bool pinhole;
  double inv_fx, inv_fy, cx, cy, skew;
  explicit RayGenerator(const CameraModel& c)
      : camera(&c),
        pinhole(c.distortion().is_zero()),
        inv_fx(1.0 / c.intrinsics().fx),
        inv_fy(1.0 / c.intrinsics().fy),
        cx(c.intrinsics().cx),
        cy(c.intrinsics().cy),
        skew(c.intrinsics().skew) {}
  // The Jacobian is filled only for a distorted camera (the pinhole solid angle is closed-form).
  Eigen::Vector3d operator()(const Eigen::Vector2d& px, CameraModel::Jacobian32* jac) const {
    if (!pinhole) return camera->ray(px, jac);
    const double yd = (px.y() - cy) * inv_fy;
    const double xd = (px.x() - cx - skew * yd) * inv_fx;
    const double inv_norm = 1.0 / std::sqrt(xd * xd + yd * yd + 1.0);
    return {xd * inv_norm, yd * inv_norm, inv_norm};
  }
};

// The time strata of a pixel's n² sub-samples: a keyed shuffle (Fisher–Yates), so that time and
// position strata are independent (each time stratum holds exactly one sub-sample).
void shuffle_time_strata(std::uint64_t seed, std::uint64_t pixel_key, std::vector<int>* strata) {
  const int m = static_cast<int>(strata->size());
  for (int s = 0; s < m; ++s)
    (*strata)[static_cast<std::size_t>(s)] = s;
  for (int s = m - 1; s > 0; --s) {
    const double u = uniform(seed, pixel_key, static_cast<std::uint64_t>(s), kTimeShuffleStream);
    const int r = std::min(s, static_cast<int>(u * (s + 1)));
    std::swap((*strata)[static_cast<std::size_t>(s)], (*strata)[static_cast<std::size_t>(r)]);
  }
}
}  // namespace

RenderResult RayCaster::render(const CameraModel& camera, const RenderOptions& options) const {
  return impl_->render(impl_->still, camera, options, nullptr);
}

RenderResult RayCaster::render(const CameraModel& camera, const RenderOptions& options,
                               const ExposureSampling& exposure,
                               const ScenePoseFunction& poses) const {
  options.validate();
  exposure.validate();
  if (!poses) throw InputError("render: time-sampled rendering needs a pose function");
  const Impl& impl = *impl_;
  const RowExposureWindow span = exposure.frame_span(camera.height());
  const int steps = exposure.pose_steps;
  std::vector<ScenePoses> knots;
  knots.reserve(static_cast<std::size_t>(steps) + 1);
  for (int s = 0; s <= steps; ++s) {
    const double t =
        s == steps ? span.end_s : span.start_s + (span.end_s - span.start_s) * s / steps;
    ScenePoses p = poses(t);
    const std::string when = "render: poses at t = " + std::to_string(t) + " s";
    if (p.bodies.size() != impl.scene.bodies.size()) {
      throw InputError(when + ": " + std::to_string(p.bodies.size()) + " body poses for " +
                       std::to_string(impl.scene.bodies.size()) + " bodies");
    }
    if (!p.sun_position_cam_m.allFinite() || !(p.sun_position_cam_m.norm() > 0.0)) {
      throw InputError(when + ": the Sun's position must be finite and away from the camera");
    }
    for (std::size_t k = 0; k < p.bodies.size(); ++k) {
      const Body& b = impl.scene.bodies[k];
      const BodyPose& bp = p.bodies[k];
      const std::string who = when + ": body " + std::to_string(k) + " '" + b.name + "'";
      check_pose(who, bp.position_cam_m, bp.R_cam_body);
      if (const auto* e = std::get_if<Ellipsoid>(&b.shape)) {
        const Eigen::Vector3d c = bp.R_cam_body.transpose() * (-bp.position_cam_m);
        if (c.cwiseQuotient(e->radii_m).squaredNorm() <= 1.0) {
          throw InputError(who + ": the camera is inside the ellipsoid");
        }
      }
    }
    knots.push_back(std::move(p));
  }
  const std::unique_ptr<Impl::Geometry> geo = impl.build_motion(knots);
  return impl.render(*geo, camera, options, &exposure);
}

RenderResult RayCaster::Impl::render(const Geometry& geo, const CameraModel& camera,
                                     const RenderOptions& options,
                                     const ExposureSampling* exposure) const {
  options.validate();
  RenderResult out;
  out.roi = effective_roi(camera, options);
  const cv::Rect roi = out.roi;
  out.electrons_per_s = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(0.0));
  if (options.radiance) {
    out.radiance_W_m2_sr = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(0.0));
  }
  if (options.aux) {
    out.depth_m = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(kInf));
    out.body_index = cv::Mat(roi.height, roi.width, CV_32SC1, cv::Scalar(-1));
    out.incidence_rad = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(kNaN));
    out.emission_rad = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(kNaN));
    out.phase_rad = cv::Mat(roi.height, roi.width, CV_64FC1, cv::Scalar(kNaN));
    out.normal_cam = cv::Mat(roi.height, roi.width, CV_64FC3, cv::Scalar(kNaN, kNaN, kNaN));
  }
  const int ts = options.tile_size;
  const int tiles_x = (roi.width + ts - 1) / ts, tiles_y = (roi.height + ts - 1) / ts;
  const int n = options.samples_per_axis;
  const double inv_n2 = 1.0 / (n * n);
  const double aperture_factor =
      radiometry.optics.transmission * radiometry.optics.aperture_area_m2();
  std::atomic<std::uint64_t> primary{0}, shadow{0};
  const RayGenerator rays(camera);
  const SubsampleGrid grid(options);
  const bool pinhole = rays.pinhole;
  const double inv_fx_fy = 1.0 / (camera.intrinsics().fx * camera.intrinsics().fy);
  // e⁻ s⁻¹ per pixel from the collected sum: Φ_band(1 AU) × transmission × aperture area / n²,
  // and 1/(fx fy) of the pinhole solid angle.
  const double electron_scale =
      band.electron_flux_1au_m2_s * aperture_factor * inv_n2 * (pinhole ? inv_fx_fy : 1.0);
  const bool finite_sun = scene.sun.finite_disk;
  const RowExposureWindow span =
      exposure != nullptr ? exposure->frame_span(camera.height()) : RowExposureWindow{};
  const double inv_span = exposure != nullptr ? 1.0 / (span.end_s - span.start_s) : 0.0;

  // The static ellipsoid hit, every shaded sample of the benchmark's ellipsoid scene, takes a
  // direct path: the same operations, in the same order, as resolve(), lit(), shadow_ray() and
  // reflected() (so the same bits), written out on the frame's constants (the body's centre and
  // normal matrix, the Sun's position) instead of through the per-sample state those functions
  // rebuild for moving bodies, meshes, Sun disks and general reflectance models.
  struct StillEllipsoid {
    const Eigen::Vector3d* centre = nullptr;  // null: not a static ellipsoid
    const Eigen::Matrix3d* M = nullptr;       // normal_matrix(S)
    bool lommel_seeliger = false;             // Lommel-Seeliger without an albedo map …
    double ls_scale = 0.0;                    // … and its lit_scale()
  };
  std::vector<StillEllipsoid> still_ellipsoids(scene.bodies.size());
  const bool still_sun = geo.sun.steps() == 0 && !finite_sun;
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const EllipsoidData* ed = geo.ellipsoids[k].get();
    if (ed == nullptr || ed->moving || !still_sun) continue;
    still_ellipsoids[k].centre = &ed->still.centre;
    still_ellipsoids[k].M = &ed->M[0];
    if (!scene.bodies[k].albedo_map && shading[k].lommel_seeliger != nullptr) {
      still_ellipsoids[k].lommel_seeliger = true;
      still_ellipsoids[k].ls_scale = shading[k].lommel_seeliger->lit_scale(1.0);
    }
  }
  const Eigen::Vector3d sun0 = geo.sun.position[0];

  // One tile row's sub-samples at a time (a batch), in stages over contiguous buffers: their rays;
  // their primary hits (rtcIntersect1 back to back, as in the bare loop); for static-ellipsoid hits
  // the surface point, Sun line and cosines (other hits are shaded there and then, shadow ray
  // included); the shadow rays of the lit static-ellipsoid points (rtcOccluded1 back to back)
  // and their reflectance; and the per-pixel sums in sub-sample order. Each sub-sample gets the
  // same arithmetic, and each pixel the same sum in the same order, as one sample at a time.
  struct LitPoint {  // a lit, visible static-ellipsoid point waiting for its shadow ray
    std::size_t sample;
    unsigned body;
    double t, px, py, pz, ux, uy, uz, cos_i, cos_e, dist, inv_dist;
    Eigen::Vector3d s;
    bool shadowed;  // set by the shadow-ray stage
  };
  const int m = n * n;
  // Pixels per batch: the tile's width, fewer when that would exceed 4096 sub-samples (large
  // tiles or sample counts), so the buffers stay small.
  const int chunk = std::max(1, std::min(ts, 4096 / m));
  const auto render_tiles = [&](const tbb::blocked_range<int>& range) {
    std::uint64_t local_primary = 0, local_shadow = 0;
    std::vector<int> strata(static_cast<std::size_t>(m));
    const std::size_t batch = static_cast<std::size_t>(chunk) * static_cast<std::size_t>(m);
    std::vector<Eigen::Vector3d> dirs(batch);
    std::vector<double> taus(batch, 0.0);
    std::vector<CameraModel::Jacobian32> jacs(pinhole ? 1 : batch);
    std::vector<PrimaryHit> primary_hits(batch);
    std::vector<double> values(batch);
    std::vector<LitPoint> lit_points(batch);
    for (int tile = range.begin(); tile != range.end(); ++tile) {
      const int tx = tile % tiles_x, ty = tile / tiles_x;
      const int r0 = ty * ts, c0 = tx * ts;
      const int r1 = std::min(r0 + ts, roi.height), c1 = std::min(c0 + ts, roi.width);
      for (int r = r0; r < r1; ++r) {
        const int v = roi.y + r;
        // The row's exposure window in normalised frame time τ ∈ [0, 1].
        double tau0 = 0.0, dtau = 0.0;
        if (exposure != nullptr) {
          const RowExposureWindow w = exposure->row_window(v, camera.height());
          tau0 = (w.start_s - span.start_s) * inv_span;
          dtau = (w.end_s - w.start_s) * inv_span;
        }
        const auto key_of = [&](int c) {
          return static_cast<std::uint64_t>(v) * 0x100000000ULL +
                 static_cast<std::uint64_t>(roi.x + c);
        };
        for (int b0 = c0; b0 < c1; b0 += chunk) {
          const int b1 = std::min(b0 + chunk, c1);
          // 1. The rays (and times) of the batch's sub-samples, pixel by pixel.
          std::size_t count = 0;
          for (int c = b0; c < b1; ++c) {
            const int u = roi.x + c;
            const std::uint64_t pixel_key = key_of(c);
            if (exposure != nullptr) shuffle_time_strata(options.seed, pixel_key, &strata);
            const std::uint64_t pixel_jitter = pixel_jitter_key(options, pixel_key);
            for (int j = 0; j < n; ++j) {
              for (int i = 0; i < n; ++i, ++count) {
                const Eigen::Vector2d off = grid.offset(pixel_jitter, i, j);
                const Eigen::Vector2d px(u + off.x(), v + off.y());
                if (exposure != nullptr) {
                  const auto key = static_cast<std::uint64_t>(j * n + i);
                  const double jit = options.jitter
                                         ? uniform(options.seed, pixel_key, key, kTimeJitterStream)
                                         : 0.5;
                  taus[count] = std::clamp(
                      tau0 + dtau * (strata[static_cast<std::size_t>(key)] + jit) * inv_n2, 0.0,
                      1.0);
                }
                dirs[count] = rays(px, &jacs[pinhole ? 0 : count]);
              }
            }
          }
          local_primary += count;
          // 2. The primary rays.
          for (std::size_t s = 0; s < count; ++s)
            primary_hits[s] = cast(geo, dirs[s], taus[s]);
          // 3. The hits: static-ellipsoid points up to their shadow ray, the others in full.
          std::size_t n_lit = 0;
          for (std::size_t s = 0; s < count; ++s) {
            values[s] = 0.0;
            const PrimaryHit& ph = primary_hits[s];
            if (ph.id == RTC_INVALID_GEOMETRY_ID) continue;
            const Eigen::Vector3d& dir = dirs[s];
            const double tau = taus[s];
            const StillEllipsoid& se = still_ellipsoids[ph.id];
            if (se.centre != nullptr && ph.geom_hit == ph.id) {
              // resolve(): the point and the unit outward normal M (p − c) / |M (p − c)|.
              LitPoint& p = lit_points[n_lit];
              p.t = ph.t_hit;
              p.px = p.t * dir.x(), p.py = p.t * dir.y(), p.pz = p.t * dir.z();
              const Eigen::Vector3d& ce = *se.centre;
              const Eigen::Vector3d nv =
                  times(*se.M, p.px - ce.x(), p.py - ce.y(), p.pz - ce.z());  // as resolve()
              const double inv_n =
                  1.0 / std::sqrt(nv.x() * nv.x() + nv.y() * nv.y() + nv.z() * nv.z());
              p.ux = nv.x() * inv_n, p.uy = nv.y() * inv_n, p.uz = nv.z() * inv_n;
              // sun_line() and lit().
              const double sx = sun0.x() - p.px, sy = sun0.y() - p.py, sz = sun0.z() - p.pz;
              p.dist = std::sqrt(sx * sx + sy * sy + sz * sz);
              p.inv_dist = 1.0 / p.dist;
              p.s = Eigen::Vector3d(sx * p.inv_dist, sy * p.inv_dist, sz * p.inv_dist);
              p.cos_i = std::clamp(p.ux * p.s.x() + p.uy * p.s.y() + p.uz * p.s.z(), -1.0, 1.0);
              p.cos_e = std::clamp(-(p.ux * dir.x() + p.uy * dir.y() + p.uz * dir.z()), -1.0, 1.0);
              if (!(p.cos_i > 0.0 && p.cos_e > 0.0)) continue;
              p.sample = s;
              p.body = ph.id;
              p.shadowed = false;
              ++n_lit;
              continue;
            }
            Hit hit;
            SunLine line;
            double cos_i = 0.0, cos_e = 0.0;
            if (!resolve(geo, dir, tau, ph, &hit) ||
                !lit(geo, hit, dir, tau, &line, &cos_i, &cos_e)) {
              continue;
            }
            if (options.shadows) {
              double xi1 = 0.0, xi2 = 0.0;
              if (finite_sun) {
                const std::uint64_t pixel_key = key_of(b0 + static_cast<int>(s / m));
                const auto key = static_cast<std::uint64_t>(s % static_cast<std::size_t>(m));
                xi1 = uniform(options.seed, pixel_key, key, 2);
                xi2 = uniform(options.seed, pixel_key, key, 3);
              }
              ++local_shadow;
              if (occluded(geo, shadow_ray(geo, hit, line, xi1, xi2), tau)) continue;
            }
            values[s] = reflected(geo, hit, dir, tau, line, cos_i, cos_e);
          }
          // 4. The lit static-ellipsoid points: shadow_ray() of a point Sun (from the hit to the
          // Sun's centre, skipping the body), then the reflectance.
          if (options.shadows) {
            local_shadow += n_lit;
            for (std::size_t k = 0; k < n_lit; ++k) {
              LitPoint& p = lit_points[k];
              p.shadowed = occluded(geo, {Eigen::Vector3d(p.px, p.py, p.pz), p.s, p.dist, p.body},
                                    taus[p.sample]);
            }
          }
          for (std::size_t k = 0; k < n_lit; ++k) {
            const LitPoint& p = lit_points[k];
            if (p.shadowed) continue;
            const StillEllipsoid& se = still_ellipsoids[p.body];
            const double q = kAstronomicalUnit_m * p.inv_dist;
            if (se.lommel_seeliger) {
              values[p.sample] =
                  LommelSeeligerReflectance::lit_value_from_scale(se.ls_scale, p.cos_i, p.cos_e) *
                  (q * q);
            } else {
              Hit hit;
              hit.body = static_cast<int>(p.body);
              hit.t = p.t;
              hit.point = Eigen::Vector3d(p.px, p.py, p.pz);
              hit.normal = Eigen::Vector3d(p.ux, p.uy, p.uz);
              hit.geo_normal = hit.normal;
              values[p.sample] = reflected(geo, hit, dirs[p.sample], taus[p.sample],
                                           {sun0, p.s, p.dist, p.inv_dist}, p.cos_i, p.cos_e);
            }
          }
          // 5. The pixels: Σ r (1 AU/d)² cos θ dΩ/dpixel and Σ r (1 AU/d)² over the sub-samples.
          std::size_t s = 0;
          for (int c = b0; c < b1; ++c) {
            double collected = 0.0, reflected_sum = 0.0;
            for (int q = 0; q < m; ++q, ++s) {
              const double rs = values[s];
              if (rs == 0.0) continue;
              const Eigen::Vector3d& dir = dirs[s];
              // Aperture foreshortening cos θ and the sub-sample's solid-angle density
              // |∂d̂/∂u × ∂d̂/∂v|; without distortion that is cos³θ / (fx fy), whose constant
              // 1/(fx fy) is applied per pixel.
              const double omega = pinhole ? dir.z() * dir.z() * dir.z()
                                           : jacs[s].col(0).cross(jacs[s].col(1)).norm();
              collected += rs * dir.z() * omega;
              reflected_sum += rs;
            }
            out.electrons_per_s.at<double>(r, c) = collected * electron_scale;
            if (options.radiance) {
              out.radiance_W_m2_sr.at<double>(r, c) =
                  reflected_sum * band.irradiance_1au_W_m2 * inv_n2;
            }
            if (options.aux) {
              const int u = roi.x + c;
              // The ray through the pixel centre, at the middle of the row's window.
              const double tau = tau0 + 0.5 * dtau;
              const Eigen::Vector3d dir =
                  camera.ray({static_cast<double>(u), static_cast<double>(v)});
              Hit hit;
              if (trace(geo, dir, tau, &hit)) {
                const PhotometricGeometry g = PhotometricGeometry::from_vectors(
                    hit.normal, geo.sun_at(tau) - hit.point, -dir);
                out.depth_m.at<double>(r, c) = hit.t;
                out.body_index.at<int>(r, c) = hit.body;
                out.incidence_rad.at<double>(r, c) = g.i;
                out.emission_rad.at<double>(r, c) = g.e;
                out.phase_rad.at<double>(r, c) = g.g;
                out.normal_cam.at<cv::Vec3d>(r, c) =
                    cv::Vec3d(hit.normal.x(), hit.normal.y(), hit.normal.z());
              }
            }
          }
        }
      }
    }
    primary += local_primary;
    shadow += local_shadow;
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), render_tiles);
  out.primary_rays = primary;
  out.shadow_rays = shadow;
  return out;
}

RayCaster::RayRecord RayCaster::record_rays(const CameraModel& camera,
                                            const RenderOptions& options) const {
  options.validate();
  const cv::Rect roi = effective_roi(camera, options);
  const int n = options.samples_per_axis;
  const Impl& impl = *impl_;
  const Impl::Geometry& geo = impl.still;
  const RayGenerator generate(camera);
  const SubsampleGrid grid(options);
  RayRecord rays;
  rays.primary.reserve(static_cast<std::size_t>(roi.area()) * static_cast<std::size_t>(n * n));
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      const auto pixel_key =
          static_cast<std::uint64_t>(v) * 0x100000000ULL + static_cast<std::uint64_t>(u);
      const std::uint64_t pixel_jitter = pixel_jitter_key(options, pixel_key);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d off = grid.offset(pixel_jitter, i, j);
          CameraModel::Jacobian32 jac;
          const Eigen::Vector3d dir = generate({u + off.x(), v + off.y()}, &jac);
          rays.primary.push_back(dir);
          Impl::Hit hit;
          if (!options.shadows || !impl.trace(geo, dir, 0.0, &hit)) continue;
          // As render(): a shadow ray only where the point is lit and seen.
          Impl::SunLine line;
          double cos_i = 0.0, cos_e = 0.0;
          if (!impl.lit(geo, hit, dir, 0.0, &line, &cos_i, &cos_e)) continue;
          double xi1 = 0.0, xi2 = 0.0;
          if (impl.scene.sun.finite_disk) {
            const auto key = static_cast<std::uint64_t>(j * n + i);
            xi1 = uniform(options.seed, pixel_key, key, 2);
            xi2 = uniform(options.seed, pixel_key, key, 3);
          }
          const Impl::ShadowRay sr = impl.shadow_ray(geo, hit, line, xi1, xi2);
          rays.shadow_origin.push_back(sr.org);
          rays.shadow_direction.push_back(sr.dir);
          rays.shadow_length.push_back(sr.dist);
          rays.shadow_skip.push_back(sr.skip);
        }
      }
    }
  }
  return rays;
}

std::uint64_t RayCaster::intersect_only(const RayRecord& rays, bool include_shadow_rays,
                                        bool parallel) const {
  const Eigen::Vector3d org = Eigen::Vector3d::Zero();
  const RTCScene scene = impl_->still.rtc;
  auto primary = [&](std::size_t begin, std::size_t end) {
    std::uint64_t hits = 0;
    for (std::size_t k = begin; k < end; ++k) {
      RayContext ctx = make_context(org, rays.primary[k], kInf, 0.0, RTC_INVALID_GEOMETRY_ID);
      RTCRayHit rh = make_rayhit(org, rays.primary[k], kInf, 0.0);
      rtcIntersect1(scene, &ctx.base, &rh);
      if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) ++hits;
    }
    return hits;
  };
  auto shadow = [&](std::size_t begin, std::size_t end) {
    std::uint64_t blocked = 0;
    for (std::size_t k = begin; k < end; ++k) {
      RayContext ctx = make_context(rays.shadow_origin[k], rays.shadow_direction[k],
                                    rays.shadow_length[k], 0.0, rays.shadow_skip[k]);
      RTCRay ray =
          make_rayhit(rays.shadow_origin[k], rays.shadow_direction[k], rays.shadow_length[k], 0.0)
              .ray;
      rtcOccluded1(scene, &ctx.base, &ray);
      if (ray.tfar < 0.0f) ++blocked;
    }
    return blocked;
  };
  const std::size_t n_shadow = include_shadow_rays ? rays.shadow_origin.size() : 0;
  if (!parallel) return primary(0, rays.primary.size()) + shadow(0, n_shadow);
  std::atomic<std::uint64_t> total{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.primary.size(), 4096),
                    [&](const auto& r) { total += primary(r.begin(), r.end()); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_shadow, 4096),
                    [&](const auto& r) { total += shadow(r.begin(), r.end()); });
  return total;
}

}  // namespace opnavsim::render
