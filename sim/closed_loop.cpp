#include "sim/closed_loop.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ephem/apparent_state.hpp"
#include "ephem/body_constants.hpp"
#include "ephem/body_source.hpp"
#include "ephem/rotation_models.hpp"
#include "ephem/time_scales.hpp"
#include "opnavsim/error.hpp"
#include "opnavsim/random_stream.hpp"
#include "sim/atomic_file.hpp"
#include "sim/filter_config.hpp"
#include "sim/frame_generator.hpp"
#include "sim/nav/consistency.hpp"
#include "sim/nav/ekf.hpp"
#include "sim/nav/ephem_dynamics.hpp"
#include "sim/nav/nav_measurement.hpp"
#include "sim/nav/pipeline.hpp"
#include "sim/nav/ukf.hpp"
#include "sim/navigation_config.hpp"
#include "sim/spacecraft_dynamics.hpp"

namespace opnavsim::sim {
namespace {

namespace fs = std::filesystem;
using ephem::Body;
using json = nlohmann::json;

Eigen::Matrix3d small_rotation(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
}

// The onboard knowledge of a body's orientation: the same rotation model the scenario names.
Eigen::Matrix3d body_orientation(const BodySpec& b, const ephem::DeEphemeris& eph, double t) {
  if (b.rotation == BodySpec::Rotation::kDeLibrations)
    return ephem::moon_orientation(eph, t, ephem::LunarFrame::kMeanEarth).R_body_icrf;
  return ephem::iau_orientation(b.body, t).R_body_icrf;
}

// One scored row of estimates.csv.
struct Row {
  std::size_t frame = 0;
  std::string camera, target, status;
  double t = 0.0;
  Eigen::Matrix<double, 6, 1> truth, estimate, sigma;
  Eigen::Vector3d residual = Eigen::Vector3d::Constant(std::nan(""));
  double nis = std::nan("");
  double nees = std::nan("");  // of (r, v) against the full 6×6 covariance, after this row
  // The pipeline's fix against the true apparent body position, in the true camera frame (so
  // no attitude knowledge error enters): range error |fix| - true range, the fix's 1σ along the
  // true line of sight, and the fix's NEES against its own covariance.
  double fix_range_error = std::nan("");
  double fix_range_sigma = std::nan("");
  double fix_nees = std::nan("");
};

std::string csv_header() {
  std::string h = "frame,camera,target,status,epoch_tdb_s,epoch_utc";
  for (const char* group : {"truth", "est", "sigma"}) {
    for (const char* c : {"x_km", "y_km", "z_km", "vx_km_s", "vy_km_s", "vz_km_s"})
      h += std::string(",") + group + "_" + c;
  }
  h += ",residual_x_km,residual_y_km,residual_z_km,nis,nees";
  h += ",fix_range_error_km,fix_range_sigma_km,fix_nees\n";
  return h;
}

std::string csv_row(const Row& r) {
  std::ostringstream s;
  s.precision(15);
  s << r.frame << ',' << r.camera << ',' << r.target << ',' << r.status << ',' << r.t << ','
    << ephem::format_epoch(r.t, ephem::TimeScale::kUtc, 3);
  for (const auto* v : {&r.truth, &r.estimate, &r.sigma}) {
    for (int i = 0; i < 6; ++i)
      s << ',' << (*v)[i] / 1e3;
  }
  for (int i = 0; i < 3; ++i)
    s << ',' << r.residual[i] / 1e3;
  s << ',' << r.nis << ',' << r.nees;
  s << ',' << r.fix_range_error / 1e3 << ',' << r.fix_range_sigma / 1e3 << ',' << r.fix_nees
    << '\n';
  return s.str();
}

// Removes a temporary file unless it was committed (renamed into place).
class TemporaryFile {
 public:
  explicit TemporaryFile(fs::path final_path)
      : final_(std::move(final_path)),
        temporary_(final_.parent_path() /
                   (".tmp-" + std::to_string(::getpid()) + "-" + final_.filename().string())),
        out_(temporary_, std::ios::binary) {
    if (!out_) throw InputError(final_.string() + ": cannot write");
  }
  ~TemporaryFile() {
    if (!committed_) {
      std::error_code ignored;
      out_.close();
      fs::remove(temporary_, ignored);
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  std::ofstream& stream() { return out_; }
  void commit() {
    out_.flush();
    if (!out_) throw InputError(final_.string() + ": cannot write");
    out_.close();
    std::error_code error;
    fs::rename(temporary_, final_, error);
    if (error) throw InputError(final_.string() + ": cannot rename into place");
    committed_ = true;
  }

 private:
  fs::path final_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

class ClosedLoop {
 public:
  ClosedLoop(const Scenario& s, const ClosedLoopOptions& o, const FrameGenerator& gen)
      : s_(s),
        o_(o),
        gen_(gen),
        config_(s.navigation_config ? *s.navigation_config : NavigationConfig{}),
        eph_(std::make_shared<const ephem::DeEphemeris>(s.time.ephemeris)),
        centre_(s.spacecraft.initial_state.centre) {
    config_.pipeline.stars = false;  // attitude comes from the star tracker (filter config)
    const FilterConfig& fc = config_.filter;
    ephem::PropagatorOptions propagator;
    propagator.rel_tol = fc.rel_tol;
    auto dynamics = std::make_shared<const nav::EphemDynamics>(
        std::make_shared<const ephem::DeBodySource>(eph_),
        spacecraft_force_model(s.spacecraft, *eph_), propagator);

    // The initial estimate: the run's true initial state plus an error drawn from P0.
    const nav::StateLayout& layout = fc.options.layout;
    const int n = layout.size();
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(n, n);
    P0.diagonal().head<3>().setConstant(fc.initial_position_sigma_m * fc.initial_position_sigma_m);
    P0.diagonal().segment<3>(3).setConstant(fc.initial_velocity_sigma_m_s *
                                            fc.initial_velocity_sigma_m_s);
    x0.head<3>() = gen.initial_state().position_m;
    x0.segment<3>(3) = gen.initial_state().velocity_m_s;
    if (fc.draw_initial_error) {
      auto stream =
          make_random_stream({s.seed, o.run, 0, stream_key_from_name("closed_loop.initial_error")});
      x0.head<3>() += normal_vector3(stream, fc.initial_position_sigma_m);
      x0.segment<3>(3) += normal_vector3(stream, fc.initial_velocity_sigma_m_s);
    }
    if (const int i = layout.misalignmentIndex(); i >= 0)
      P0.diagonal().segment<3>(i).setConstant(fc.misalignment_sigma_rad *
                                              fc.misalignment_sigma_rad);
    if (const int i = layout.radiusScaleIndex(); i >= 0)
      P0(i, i) = fc.radius_scale_sigma * fc.radius_scale_sigma;
    if (const int i = layout.srpIndex(); i >= 0) {
      x0[i] = s.spacecraft.force_model.srp.cr;
      P0(i, i) = fc.srp_coefficient_sigma * fc.srp_coefficient_sigma;
    }
    if (const int i = layout.gaussMarkovIndex(); i >= 0) {
      const double sg = fc.options.process_noise.gauss_markov_sigma_m_s2;
      P0.diagonal().segment<3>(i).setConstant(sg * sg);
    }
    const double t0 = s.time.start_tdb_s;
    if (fc.type == FilterConfig::Type::kEkf)
      filter_ = std::make_unique<nav::Ekf>(dynamics, fc.options, t0, x0, P0);
    else
      filter_ = std::make_unique<nav::Ukf>(dynamics, fc.options, t0, x0, P0);

    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
      if (s.bodies[i].satellite) continue;  // no onboard ephemeris or limb model for these
      const Body b = s.bodies[i].body;
      if (fc.targets.empty() ||
          std::find(fc.targets.begin(), fc.targets.end(), b) != fc.targets.end())
        targets_.push_back(i);
    }
  }

  // Navigates on one frame: every target, in the scenario's body order; then scores the
  // estimate against truth.
  std::vector<Row> process(const GeneratedFrame& f) {
    const double t = f.info.epoch_tdb_s;
    filter_->propagate_to(t);
    const FilterConfig& fc = config_.filter;

    // The star tracker: the true attitude with a seeded knowledge error.
    auto stream = make_random_stream(
        {s_.seed, o_.run, f.info.index, stream_key_from_name("closed_loop.star_tracker")});
    const Eigen::Matrix3d R_cam_icrf =
        small_rotation(normal_vector3(stream, fc.attitude_knowledge_sigma_rad)) * f.R_cam_icrf;
    const Eigen::Matrix3d R_icrf_cam = R_cam_icrf.transpose();
    const Eigen::Matrix3d P_theta = Eigen::Matrix3d::Identity() * fc.attitude_knowledge_sigma_rad *
                                    fc.attitude_knowledge_sigma_rad;
    const cv::Mat image = render::as_cv_mat(f.image);
    const render::CameraModel& camera = gen_.camera_model(f.info.camera);
    const std::string camera_name = s_.cameras[f.info.camera].name;

    std::vector<Row> rows;
    for (std::size_t i : targets_) {
      const BodySpec& spec = s_.bodies[i];
      Row row;
      row.frame = f.info.index;
      row.camera = camera_name;
      row.target = std::string(ephem::body_name(spec.body));
      row.t = t;
      // The prior, from the filter's prediction and the onboard ephemeris.
      const Eigen::Vector3d r_est = filter_->state().head<3>();
      const Eigen::Vector3d v_est = filter_->state().segment<3>(3);
      const ephem::StateVector centre = eph_->state(centre_, Body::kSolarSystemBarycenter, t);
      const ephem::StateVector observer{centre.position_m + r_est, centre.velocity_m_s + v_est};
      const ephem::Correction correction = s_.rendering.correction;
      const ephem::ApparentState body =
          ephem::apparent_state(*eph_, spec.body, observer, t, correction);
      const ephem::ApparentState sun =
          ephem::apparent_state(*eph_, Body::kSun, observer, t, correction);
      const Eigen::Vector3d rho = body.state.position_m;
      if ((R_cam_icrf * rho).z() <= 0.0) {
        row.status = "behind_camera";
        rows.push_back(score(row, f));
        continue;
      }
      const Eigen::Vector3d radii = ephem::iau_radii_m(spec.body);
      const double altitude = config_.limb_altitude_for(spec.body);
      const nav::NavigationFrame frame{
          image,
          camera,
          {radii[0] + altitude, radii[1] + altitude, radii[2] + altitude},
          R_cam_icrf * body_orientation(spec, *eph_, t - body.light_time_s).transpose(),
          R_cam_icrf * rho,
          (R_cam_icrf * (sun.state.position_m - rho)).normalized(),
          R_cam_icrf,
          {}};
      const nav::NavigationResult result =
          nav::runNavigation(frame, config_.pipeline_for(spec.body));
      if (!result.position) {
        row.status = result.failure.empty() ? "no_position" : sanitise(result.failure);
        ++summary_.not_measured[row.status];
        rows.push_back(score(row, f));
        continue;
      }
      // The apparent body position relative to the centre, as the filter's model wants it:
      // the geometric position plus the light-time and aberration offsets at the estimate.
      const Eigen::Vector3d body_position = r_est + rho;
      const nav::NavMeasurement m =
          nav::positionMeasurement(t, *result.position, R_icrf_cam, body_position, P_theta);
      score_fix(row, *result.position, f, i);
      const nav::UpdateResult u = filter_->update(m);
      row.status = u.accepted ? "accepted" : "rejected";
      row.residual = u.innovation.head<3>();
      row.nis = u.nis;
      if (u.accepted) {
        ++summary_.measurements_accepted;
        nis_sum_ += u.nis;
        summary_.nis_dimension += static_cast<std::size_t>(u.innovation.size());
        summary_.update_scores.push_back(
            {f.info.index, u.nis, static_cast<int>(u.innovation.size())});
      } else {
        ++summary_.measurements_rejected;
      }
      rows.push_back(score(row, f));
    }
    if (targets_.empty()) {
      Row row;
      row.frame = f.info.index;
      row.camera = camera_name;
      row.status = "no_target";
      row.t = t;
      rows.push_back(score(row, f));
    }
    // The frame's score, after all its updates.
    const Eigen::Matrix<double, 6, 1> e = filter_->state().head<6>() - truth6(f);
    const Eigen::MatrixXd P = filter_->covariance().topLeftCorner<6, 6>();
    const double nees = nav::normalizedSquaredError(e, P);
    nees_sum_ += nees;
    summary_.frame_scores.push_back(
        {f.info.index, t, nees, e.head<3>().norm(), std::sqrt(P.topLeftCorner<3, 3>().trace())});
    position_sq_ += e.head<3>().squaredNorm();
    velocity_sq_ += e.tail<3>().squaredNorm();
    ++summary_.frames;
    summary_.final_position_error_m = e.head<3>().norm();
    summary_.final_velocity_error_m_s = e.tail<3>().norm();
    summary_.final_position_sigma_m = std::sqrt(P.topLeftCorner<3, 3>().trace());
    return rows;
  }

  ClosedLoopSummary finish() {
    ClosedLoopSummary out = summary_;
    if (out.frames > 0) {
      const double n = static_cast<double>(out.frames);
      out.rms_position_error_m = std::sqrt(position_sq_ / n);
      out.rms_velocity_error_m_s = std::sqrt(velocity_sq_ / n);
      out.anees = nees_sum_ / n;
      // n · ANEES ~ χ²(6 n) when the errors at the frames are independent; they are not (one
      // trajectory), so the interval is indicative for a single run and exact over many runs.
      const nav::Chi2Interval interval =
          nav::chiSquaredInterval(6.0 * n, 0.95, static_cast<int>(out.frames));
      out.anees_lower = interval.lower;
      out.anees_upper = interval.upper;
    }
    if (out.measurements_accepted > 0) {
      out.mean_nis = nis_sum_ / static_cast<double>(out.measurements_accepted);
      const nav::Chi2Interval interval =
          nav::chiSquaredInterval(static_cast<double>(out.nis_dimension), 0.95,
                                  static_cast<int>(out.measurements_accepted));
      out.nis_lower = interval.lower;
      out.nis_upper = interval.upper;
    }
    return out;
  }

 private:
  static std::string sanitise(std::string text) {
    for (char& c : text) {
      if (c == ',' || c == '\n' || c == '"') c = ';';
    }
    return text;
  }

  Eigen::Matrix<double, 6, 1> truth6(const GeneratedFrame& f) const {
    Eigen::Matrix<double, 6, 1> x;
    x << f.spacecraft.position_m, f.spacecraft.velocity_m_s;
    return x;
  }

  // Scores a fix against the truth of scenario body `body` in frame f.
  static void score_fix(Row& row, const nav::PositionMeasurement& fix, const GeneratedFrame& f,
                        std::size_t body) {
    for (const render::BodyTruth& b : f.geometry.bodies) {
      if (b.index != static_cast<int>(body)) continue;
      const Eigen::Vector3d u = b.position_cam_m.normalized();
      row.fix_range_error = fix.r_cam.norm() - b.position_cam_m.norm();
      row.fix_range_sigma = std::sqrt(u.dot(fix.P_cam * u));
      row.fix_nees = nav::normalizedSquaredError(fix.r_cam - b.position_cam_m, fix.P_cam);
    }
  }

  Row score(Row row, const GeneratedFrame& f) const {
    row.truth = truth6(f);
    row.estimate = filter_->state().head<6>();
    row.sigma = filter_->covariance().diagonal().head<6>().cwiseSqrt();
    row.nees = nav::normalizedSquaredError(row.estimate - row.truth,
                                           filter_->covariance().topLeftCorner<6, 6>());
    return row;
  }

  const Scenario& s_;
  const ClosedLoopOptions& o_;
  const FrameGenerator& gen_;
  NavigationConfig config_;
  std::shared_ptr<const ephem::DeEphemeris> eph_;
  Body centre_;
  std::unique_ptr<nav::NavigationFilter> filter_;
  std::vector<std::size_t> targets_;
  ClosedLoopSummary summary_;
  double nees_sum_ = 0.0, nis_sum_ = 0.0, position_sq_ = 0.0, velocity_sq_ = 0.0;
};

json summary_json(const Scenario& s, const ClosedLoopOptions& o, const ClosedLoopSummary& r) {
  const FilterConfig& fc = s.navigation_config ? s.navigation_config->filter : FilterConfig{};
  return {{"scenario", s.name},
          {"run", o.run},
          {"seed", s.seed},
          {"filter", filter_type_name(fc.type)},
          {"frames_processed", r.frames},
          {"measurements_accepted", r.measurements_accepted},
          {"measurements_rejected", r.measurements_rejected},
          {"frames_not_measured", r.not_measured},
          {"rms_position_error_m", r.rms_position_error_m},
          {"rms_velocity_error_m_s", r.rms_velocity_error_m_s},
          {"final_position_error_m", r.final_position_error_m},
          {"final_velocity_error_m_s", r.final_velocity_error_m_s},
          {"final_position_sigma_m", r.final_position_sigma_m},
          {"nees",
           {{"anees", r.anees},
            {"dimension", 6},
            {"interval_95", {r.anees_lower, r.anees_upper}},
            {"consistent", r.anees >= r.anees_lower && r.anees <= r.anees_upper}}},
          {"mean_nis", r.mean_nis},
          {"nis",
           {{"mean", r.mean_nis},
            {"updates", r.measurements_accepted},
            {"dimension", r.nis_dimension},
            {"interval_95", {r.nis_lower, r.nis_upper}},
            {"consistent", r.measurements_accepted > 0 && r.mean_nis >= r.nis_lower &&
                               r.mean_nis <= r.nis_upper}}},
          {"seconds", r.seconds}};
}

}  // namespace

ClosedLoopSummary run_closed_loop(const Scenario& scenario, const ClosedLoopOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const FrameGenerator gen(scenario, o.run);
  const std::size_t total = gen.frames().size();
  const std::size_t end = o.frames.end.value_or(total);
  if (o.frames.begin >= total || end > total || end <= o.frames.begin) {
    throw InputError("--frames: the range " + std::to_string(o.frames.begin) + ":" +
                     std::to_string(end) + " is outside the scenario's " + std::to_string(total) +
                     " frames");
  }
  ClosedLoop loop(scenario, o, gen);  // validates the filter set-up before anything is written
  std::error_code error;
  fs::create_directories(o.out, error);
  if (error) throw InputError(o.out.string() + ": cannot create the output directory");

  TemporaryFile csv(o.out / "estimates.csv");
  csv.stream() << csv_header();
  const int jobs = o.jobs > 0 ? o.jobs : tbb::info::default_concurrency();
  std::size_t next = o.frames.begin;
  // Frames render in parallel (at most `jobs` in flight); navigation and the filter take them
  // in frame order.
  tbb::parallel_pipeline(
      static_cast<std::size_t>(jobs),
      tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                          [&](tbb::flow_control& fc) -> std::size_t {
                                            if (next >= end) {
                                              fc.stop();
                                              return 0;
                                            }
                                            return next++;
                                          }) &
          tbb::make_filter<std::size_t, std::shared_ptr<GeneratedFrame>>(
              tbb::filter_mode::parallel,
              [&](std::size_t k) { return std::make_shared<GeneratedFrame>(gen.generate(k)); }) &
          tbb::make_filter<std::shared_ptr<GeneratedFrame>, void>(
              tbb::filter_mode::serial_in_order, [&](const std::shared_ptr<GeneratedFrame>& f) {
                for (const Row& row : loop.process(*f))
                  csv.stream() << csv_row(row);
                if (o.log != nullptr) {
                  std::fprintf(o.log, "opnavsim run: frame %zu (%zu/%zu)\n", f->info.index,
                               f->info.index - o.frames.begin + 1, end - o.frames.begin);
                  std::fflush(o.log);
                }
              }));
  ClosedLoopSummary summary = loop.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  csv.commit();
  write_text_atomically(o.out / "summary.json", summary_json(scenario, o, summary).dump(2) + "\n");
  return summary;
}

std::string format_summary(const ClosedLoopSummary& r) {
  char buffer[2048];
  std::string reasons;
  for (const auto& [reason, count] : r.not_measured)
    reasons += "\n  not measured: " + std::to_string(count) + " × " + reason;
  std::snprintf(buffer, sizeof buffer,
                "frames processed: %zu; measurements accepted %zu, rejected by the gate %zu%s\n"
                "position error: RMS %.3f km, final %.3f km (1-sigma %.3f km)\n"
                "velocity error: RMS %.4f m/s, final %.4f m/s\n"
                "ANEES (r, v): %.2f, 95%% interval [%.2f, %.2f] (frames of one run are correlated: "
                "indicative)\n"
                "mean NIS: %.2f over %zu updates, 95%% interval [%.2f, %.2f]\n"
                "time: %.1f s\n",
                r.frames, r.measurements_accepted, r.measurements_rejected, reasons.c_str(),
                r.rms_position_error_m / 1e3, r.final_position_error_m / 1e3,
                r.final_position_sigma_m / 1e3, r.rms_velocity_error_m_s,
                r.final_velocity_error_m_s, r.anees, r.anees_lower, r.anees_upper, r.mean_nis,
                r.measurements_accepted, r.nis_lower, r.nis_upper, r.seconds);
  return buffer;
}

}  // namespace opnavsim::sim
