// The SPT study end to end (the study's settings) on a short scenario list: the healthy case, then knees passive at 50
// and 40 N.m (warm-started in that order, as the study does). Checks convergence, the fine-grid constraint check, the
// prescribed knee torques and the direction of the trend (more FES torque, less hand force); one scenario with its
// torque limits over whole pieces (interval mode, docs/interval.md); and the configuration's bad-input paths.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include <mcmotion/spt/study.hpp>

namespace spt = mcmotion::spt;

namespace {

spt::Config ci_config() {
  spt::Config c;
  c.problem.threads = 2;
  c.scenarios = {{"Sc1", std::nullopt}, {"Sc6", 40.0}, {"Sc7", 50.0}};
  return c;
}

TEST(SptStudy, ThreeScenariosConvergeAndFesReducesHandForces) {
  const spt::Config c = ci_config();
  spt::RunOptions run;
  // A folder of this process: two test runs at a time (two checkouts) must not read each other's files.
  run.output = (std::filesystem::temp_directory_path() / ("mcmotion_test_spt_" + std::to_string(::getpid()))).string();
  run.quiet = true;
  std::filesystem::remove_all(run.output);
  const auto results = spt::run_study(c, c.scenarios, run);
  ASSERT_EQ(results.size(), 3u);
  for (const auto& r : results) {
    SCOPED_TRACE(r.name + ": " + r.status + "\n" + r.report);
    EXPECT_TRUE(r.success);
    EXPECT_LE(r.max_violation, c.acceptable_violation);
    EXPECT_GT(r.duration, c.problem.duration_min);
    EXPECT_GT(r.peak_leading, 0.1 * r.body_weight);
    if (r.knee_torque) {
      EXPECT_LT(r.knee_torque_error, 1e-6);  // eq. 7 holds exactly, between samples too
    }
    // The whole-motion certificate: accepted, and never below what the fine grid sees (it bounds every instant).
    EXPECT_LE(r.whole_motion_excess, c.acceptable_violation) << r.certificate;
    ASSERT_TRUE(r.whole_motion_terms.count("contact_placement") && r.whole_motion_terms.count("friction"))
        << r.certificate;
    EXPECT_GE(r.whole_motion_terms.at("contact_placement"), r.placement_violation - 1e-9) << r.certificate;
    EXPECT_GE(r.whole_motion_terms.at("friction"), r.friction_violation - 1e-9) << r.certificate;
    EXPECT_LT(r.whole_motion_error, 1e-3) << r.certificate;
  }
  // Sc7 (50 N.m) needs less from the arms than Sc6 (40 N.m).
  EXPECT_LT(results[2].peak_leading, results[1].peak_leading);
  EXPECT_LT(results[2].peak_trailing, results[1].peak_trailing);
  for (const char* f :
       {"study_summary.json", "study_summary.csv", "Sc1_trajectory.csv", "Sc7_solution.json", "Sc7_summary.json",
        "Sc7_skeleton.csv", "Sc7_motion.xml", "model.xml", "model.urdf", "viewer_scene.json"})
    EXPECT_TRUE(std::filesystem::exists(run.output + "/" + f)) << f;
  // A solution file restarts its scenario.
  auto sp = spt::build_scenario(c, c.scenarios[2]);
  const Eigen::VectorXd x = spt::read_solution(run.output + "/Sc7_solution.json", *sp->problem);
  EXPECT_NEAR(sp->problem->duration(x), results[2].duration, 1e-12);
  // It carries the solve's multipliers and row names (warm starts from a file as from a neighbour).
  mcmotion::nlp::SolveResult m;
  std::vector<std::string> keys;
  ASSERT_TRUE(spt::read_multipliers(run.output + "/Sc7_solution.json", x, m, keys));
  EXPECT_EQ(keys, sp->problem->row_keys());
  EXPECT_EQ(m.lambda.size(), sp->problem->n_constraints());
  EXPECT_EQ(m.z_lower.size(), x.size());
  EXPECT_GT(m.lambda.cwiseAbs().maxCoeff(), 0.0);
  mcmotion::io::write_file_atomically(run.output + "/plain.json", R"({"x": [1, 2]})");
  EXPECT_FALSE(spt::read_multipliers(run.output + "/plain.json", x, m, keys));
  mcmotion::io::write_file_atomically(run.output + "/badm.json", R"({"x": [1], "multipliers": {"lambda": "a"}})");
  EXPECT_THROW(spt::read_multipliers(run.output + "/badm.json", x, m, keys), std::invalid_argument);
  // ... and a malformed one is rejected with the reason.
  mcmotion::io::write_file_atomically(run.output + "/bad.json", R"({"x": ["a"]})");
  EXPECT_THROW(spt::read_solution(run.output + "/bad.json", *sp->problem), std::invalid_argument);
  EXPECT_THROW(spt::read_solution(run.output + "/Sc7_summary.json", *sp->problem), std::invalid_argument);  // no "x"
  if (!HasFailure()) std::filesystem::remove_all(run.output);  // kept for inspection when something failed
}

// Interval mode on the SPT: Sc7 (coarser, 10 control points) with no torque margin and flat palms (with the
// study's handle grip this grid solution keeps every torque within its limits between samples too:
// r_shoulder_rotation 49.77 of 50, measured, so it could not show the difference). The grid solution exceeds a
// torque limit between its samples; with the torque limits over whole pieces (interval mode, warm-started
// from it) a dense check, 100 points per knot span, finds no torque above its limit beyond Ipopt's
// constraint tolerance plus the reported truncation, and the scenario stays accepted.
TEST(SptStudy, IntervalTorqueLimitsHoldBetweenSamplesWhereTheGridDoesNot) {
  spt::Config c;
  c.problem.threads = 2;
  c.problem.n_ctrl = 10;
  c.problem.torque_limit_margin = 0.0;
  c.hand_grip = "palm";
  c.interval_terms = {"torque_limit"};  // the torque rows only: what the grid solution gets wrong here
  const spt::Scenario sc{"Sc7", 50.0};
  const mcmotion::nlp::SolverOptions so = spt::solver_options(c);
  auto dense = [](const mcmotion::nlp::MotionProblem& p, const Eigen::VectorXd& x) {
    const int spans = static_cast<int>(p.knots().spans().size());
    const int factor = (100 * spans + p.n_samples() - 1) / p.n_samples();
    return mcmotion::nlp::check_constraints(p, x, factor);
  };
  auto torque = [](const mcmotion::nlp::ConstraintReport& rep) {
    for (const auto& e : rep.worst)
      if (e.term == "torque_limit") return e;
    ADD_FAILURE() << "no torque_limit term";
    return mcmotion::nlp::ConstraintEntry{};
  };

  auto grid = spt::build_scenario(c, sc);
  const mcmotion::nlp::SolveResult gs = mcmotion::nlp::solve(*grid->problem, spt::initial_guess(*grid, c), so);
  ASSERT_TRUE(gs.success) << gs.status;
  const auto gd = dense(*grid->problem, gs.x);
  const auto gt = torque(gd);

  c.evaluation = "interval";
  auto iv = spt::build_scenario(c, sc);
  mcmotion::nlp::MotionProblem& p = *iv->problem;
  ASSERT_TRUE(p.has_interval_terms());
  const mcmotion::nlp::SolveResult is = mcmotion::nlp::solve_refined(p, gs.x, so, spt::refine_options(c));
  ASSERT_TRUE(is.success) << is.status;
  const auto id = dense(p, is.x);
  const auto it = torque(id);
  spt::ScenarioResult rg, r;
  spt::measure_solution(*grid, sc, gs.x, rg);
  spt::measure_solution(*iv, sc, is.x, r);
  std::printf(
      "Sc7, %d dense points: grid worst torque %s %.4f of %.0f (violation %.3e), %d iterations; interval worst %s %.4f "
      "(violation %.3e), truncation %.3e, %zu pieces, %d refinements, %d iterations; peak hand force grid/interval "
      "%.1f N / %.1f N\n",
      gd.grid_points, gt.row.c_str(), gt.value, gt.upper, gt.violation, gs.iterations, it.row.c_str(), it.value,
      it.violation, is.max_truncation, p.pieces().size(), is.refinements, is.iterations, rg.peak_leading,
      r.peak_leading);
  EXPECT_GT(gt.violation, 1e-3) << "the grid solution should exceed a torque limit between its samples";
  EXPECT_LE(is.max_truncation, c.refine.truncation_tolerance);
  EXPECT_EQ(is.interval_gaps, "");
  EXPECT_LE(it.violation, 1e-4 + is.max_truncation) << it.row << " at s = " << it.s;
  EXPECT_LT(r.knee_torque_error, 1e-6);
  EXPECT_LE(r.max_violation, c.acceptable_violation) << r.report;
  EXPECT_GE(is.cost, gs.cost - 1e-6 * std::abs(gs.cost));  // tighter constraints (by the hull gap)
  // The whole-motion certificate sees the grid solution's torque excess (at least what the dense check
  // found) and certifies the interval solution's torques.
  const mcmotion::nlp::Certificate gc = mcmotion::nlp::certify_constraints(*grid->problem, gs.x);
  const mcmotion::nlp::Certificate ic = mcmotion::nlp::certify_constraints(p, is.x);
  std::printf("certificate, torque limits: grid %.4e, interval %.4e (interpolation error %.1e / %.1e)\n",
              gc.excess("torque_limit"), ic.excess("torque_limit"), gc.max_error, ic.max_error);
  EXPECT_GE(gc.excess("torque_limit"), gt.violation - 1e-9);
  EXPECT_LE(ic.excess("torque_limit"), 1e-4 + is.max_truncation + ic.max_error) << ic.summary();
}

// The configuration as text (issue 20): strict JSON, integers that are integers, names that are file
// names; every error names the source and the key.
TEST(SptConfig, HostileTextIsAClearError) {
  auto error_of = [](const std::string& text) {
    try {
      spt::config_from_text(text, "cfg.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto contains = [](const std::string& text, const std::string& fragment) {
    return text.find(fragment) != std::string::npos;
  };
  EXPECT_PRED2(contains, error_of(R"({"scenarios": [{"name": "a", "name": "b"}]})"),
               "cfg.json: duplicate key 'scenarios[].name'");
  EXPECT_PRED2(contains, error_of(R"({"solver": {"ipopt_options": {"tol": 1, "tol": 2}}})"),
               "duplicate key 'solver.ipopt_options.tol'");
  EXPECT_PRED2(contains, error_of(R"({"subject": {}, "subject": {}})"), "duplicate key 'subject'");
  EXPECT_PRED2(contains, error_of(R"({} [])"), "cfg.json: not valid JSON");
  EXPECT_PRED2(contains, error_of(R"({"spline": {"degree": 5.9}})"), "cfg.json: spline.degree: must be an integer");
  EXPECT_PRED2(contains, error_of(R"({"spline": {"degree": -4294967291}})"), "spline.degree: integer out of range");
  EXPECT_PRED2(contains, error_of(R"({"spline": {"degree": true}})"), "spline.degree: must be an integer, not boolean");
  EXPECT_PRED2(contains, error_of(R"({"solver": {"ipopt_options": {"max_iter": 3.5e10}}})"), "no error");  // a real
  EXPECT_PRED2(contains, error_of(R"({"solver": {"ipopt_options": {"max_iter": 30000000000}}})"),
               "solver.ipopt_options.max_iter: integer out of range");
  EXPECT_PRED2(contains, error_of(R"({"subject": {"mass": "75"}})"), "subject.mass: must be a number, not string");
  EXPECT_PRED2(contains, error_of(R"({"subject": {"mass": 1e999}})"), "cfg.json: not valid JSON");
  EXPECT_PRED2(contains, error_of(R"({"scenarios": [{"name": "a/b"}]})"), "scenarios[0].name 'a/b'");
  EXPECT_PRED2(contains, error_of(R"({"scenarios": [{"name": ".."}]})"), "scenarios[0].name '..'");
  EXPECT_PRED2(contains, error_of("{\"scenarios\": [{\"name\": \"Sc\\u0001\"}]}"), "scenarios[0].name 'Sc\\x01'");
  EXPECT_PRED2(contains, error_of(R"({"scenarios": {"name": "a"}})"), "scenarios: must be an array");
  EXPECT_PRED2(contains, error_of(R"({"scenarios": [{"knee_torque": 3}]})"), "scenarios[0]: has no name");
  EXPECT_PRED2(contains, error_of(R"({"constraints": {"interval_terms": "torque_limit"}})"),
               "constraints.interval_terms: must be an array of strings");
  EXPECT_PRED2(contains, error_of("{\"subject\": {\"sex\": \"m\xffle\"}}"), "not valid JSON");
  EXPECT_PRED2(contains, error_of(R"({"spline": {"degree": 5.0}})"), "no error");  // an integral real is that integer
  // What the study writes (config_used.json) reads back to the same configuration.
  const spt::Config defaults;
  const std::string written = spt::config_to_json(defaults).dump();
  EXPECT_EQ(spt::config_to_json(spt::config_from_text(written, "config_used.json")).dump(), written);
}

TEST(SptConfig, RejectsBadInput) {
  using nlohmann::json;
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"subjct": {}})")), std::invalid_argument);             // typo
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"subject": {"mass": -3}})")), std::invalid_argument);  // range
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"contacts": {"left_hand": {"position": [1, 2]}}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"evaluation": "everywhere"}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"interval_pieces": 0}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"interval_polynomial": "pade"}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"retry_from_guess": "sometimes"}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"hessian": "bfgs"}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"hessian": 1}})")), std::exception);
  for (const char* h : {"exact", "limited-memory", "auto"}) {  // read and written back
    const spt::Config c = spt::config_from_json(json{{"solver", {{"hessian", h}}}});
    EXPECT_EQ(spt::config_to_json(c)["solver"]["hessian"], h);
  }
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"truncation_tolerance": 0}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"contacts": {"hand_points": "fingertips"}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"contacts": {"seat_tilt_deg": -5}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"contacts": {"seat_tilt_deg": 90}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"contacts": {"hand_grip": "pinch"}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"ipopt_options": {"acceptable_iter": [5]}}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"ipopt_options": 5}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"stall_iterations": -3}})")), std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"solver": {"stall_relative_change": -1e-6}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"subject": {"effort_override": {"lumbar_rotation": -1}}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"scenarios": [{"name": "A"}, {"name": "A"}]})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"term_truncation_tolerance": {"friction": 0}}})")),
               std::invalid_argument);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"term_focus_margin": {"friction": "wide"}}})")),
               std::exception);
  EXPECT_THROW(spt::config_from_json(json::parse(R"({"constraints": {"term_focus_margin": 0.5}})")),
               std::invalid_argument);
  EXPECT_THROW(
      spt::config_from_json(json::parse(R"({"constraints": {"evaluation": "interval", "placement_band": 0}})")),
      std::invalid_argument);
  EXPECT_NO_THROW(
      spt::config_from_json(json::parse(R"({"constraints": {"placement_band": 0}})")));  // grid mode: no band needed
  EXPECT_THROW(spt::load_config("/nonexistent/spt.json"), std::invalid_argument);
  const spt::Config c = spt::config_from_json(json::parse(
      R"({"subject": {"mass": 80}, "solver": {"ipopt_options": {"acceptable_iter": 5, "acceptable_obj_change_tol": 1e-6, "mu_oracle": "loqo"}, "stall_iterations": 12},
          "constraints": {"term_truncation_tolerance": {"friction": 1e-3}},
          "scenarios": [{"name": "X", "knee_torque": 25}]})"));
  EXPECT_EQ(spt::refine_options(c).truncation_for("friction"), 1e-3);
  EXPECT_EQ(spt::refine_options(c).truncation_for("contact_placement_band"), 1e-4);  // merged into the defaults
  EXPECT_EQ(spt::refine_options(c).truncation_for("torque_limit"), c.refine.truncation_tolerance);
  const mcmotion::nlp::SolverOptions& so = spt::solver_options(c);
  EXPECT_EQ(so.integer_options.at("acceptable_iter"), 5);
  EXPECT_EQ(so.numeric_options.at("acceptable_obj_change_tol"), 1e-6);
  EXPECT_EQ(so.string_options.at("mu_oracle"), "loqo");
  EXPECT_EQ(c.mass, 80.0);
  EXPECT_EQ(c.solver.stall_iterations, 12);
  ASSERT_EQ(c.scenarios.size(), 1u);
  EXPECT_EQ(*c.scenarios[0].knee_torque, 25.0);
  // The written configuration reads back to the same values.
  const spt::Config d = spt::config_from_json(spt::config_to_json(c));
  EXPECT_EQ(spt::config_to_json(d), spt::config_to_json(c));
}

TEST(SptConfig, InjuryLevelsReadBackAndSplitTheirRowsByOmegasRank) {
  const spt::Config c = spt::load_config(MCMOTION_SPT_DIR "/injury_levels.json");
  EXPECT_EQ(c.injury.passive_moments, (std::vector<std::string>{"hips", "knees", "ankles"}));
  EXPECT_EQ(c.injury.uncarried, "hold");
  ASSERT_EQ(c.scenarios.size(), 18u);
  EXPECT_EQ(c.scenarios[17].passive, (std::vector<std::string>{"ankles", "hips"}));
  EXPECT_EQ(spt::config_to_json(spt::config_from_json(spt::config_to_json(c))), spt::config_to_json(c));
  EXPECT_NO_THROW(spt::check_config(c));
  const mcmotion::human::HumanModel h = spt::build_human(c);
  const auto contacts = spt::build_contacts(h, c);
  // Knees and ankles (KA*): 8 rows, all carried. Knees, ankles and hips (KAH*): 14 rows, two held.
  const spt::ConstantTorqueSet ka = spt::constant_torque_set(h.model, c.scenarios[9], 9);
  EXPECT_EQ(ka.names.size(), 8u);
  EXPECT_EQ(ka.targets[0], -30.0);
  EXPECT_EQ(ka.targets[7], 0.0);
  const spt::ConstantTorqueSplit a = spt::split_constant_torque(h.model, contacts, ka, {h.sitting}, c, "KA30");
  EXPECT_TRUE(a.held.names.empty());
  const spt::ConstantTorqueSet kah = spt::constant_torque_set(h.model, c.scenarios[15], 15);
  const spt::ConstantTorqueSplit b = spt::split_constant_torque(h.model, contacts, kah, {h.sitting}, c, "KAH30");
  EXPECT_EQ(b.held.names, (std::vector<std::string>{"l_hip_rotation", "r_hip_rotation"}));
  EXPECT_EQ(b.carried.names.size(), 12u);
  EXPECT_EQ(b.held.targets.size(), 2);
  // The passive moments: every hip, knee and ankle coordinate with a published moment (not the ankles'
  // axial rotation).
  EXPECT_EQ(spt::study_passive_torques(h.model, c).size(), 2 * (3 + 1 + 2));
  // "refuse" turns the held rows into an error naming them and the scenario.
  spt::Config r = c;
  r.injury.uncarried = "refuse";
  try {
    spt::check_config(r);
    ADD_FAILURE() << "a passive set the contacts cannot carry was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenarios[12] (KAH0).passive"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'l_hip_rotation', 'r_hip_rotation'"), std::string::npos) << e.what();
  }
}

TEST(SptConfig, PaperFileMatchesTheDefaults) {
  const spt::Config file = spt::load_config(MCMOTION_SPT_DIR "/spt_paper.json");
  EXPECT_EQ(spt::config_to_json(file), spt::config_to_json(spt::Config{}));
}

}  // namespace
