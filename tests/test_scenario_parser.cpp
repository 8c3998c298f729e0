// The scenario parser (scenarios/src/scenario_toml.cpp, scenarios/README.md): the bad-input
// corpus (tests/scenarios_bad/, one problem per file, expected message on its first line), the
// paper's case as a file against sasmc::paper_sim(), a positive test for every key, and
// properties: mutated files only ever fail with a located InputError.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"

using namespace sasmc;
namespace fs = std::filesystem;

namespace {

const fs::path source_dir{sasmc::test::source_dir()};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the InputError that parsing `text` throws ("" when it parses).
std::string error_of(const std::string& text, const std::string& path = "t.toml") {
  try {
    (void)parse_scenario(text, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// "PATH:LINE: " with LINE >= 1.
bool located(const std::string& msg, const std::string& path) {
  if (!starts_with(msg, path + ":")) return false;
  std::size_t i = path.size() + 1, digits = 0;
  while (i < msg.size() && std::isdigit(static_cast<unsigned char>(msg[i]))) ++i, ++digits;
  return digits > 0 && msg[path.size() + 1] != '0' && msg.compare(i, 2, ": ") == 0;
}

const char* minimal = R"toml([scenario]
name = "m"

[[controller]]
preset = "SASMC I"
)toml";

void expect_same_params(const ControllerParams<Scara2>& a, const ControllerParams<Scara2>& b, const std::string& who) {
  SCOPED_TRACE(who);
  EXPECT_EQ(a.compensator.A_z, b.compensator.A_z);
  EXPECT_EQ(a.compensator.B_z, b.compensator.B_z);
  EXPECT_EQ(a.compensator.C_z, b.compensator.C_z);
  EXPECT_EQ(a.compensator.D_z, b.compensator.D_z);
  EXPECT_EQ(a.K_xi, b.K_xi);
  EXPECT_EQ(a.robust.kind, b.robust.kind);
  EXPECT_EQ(a.robust.h_f, b.robust.h_f);
  EXPECT_EQ(a.robust.beta_max, b.robust.beta_max);
  EXPECT_EQ(a.robust.epsilon, b.robust.epsilon);
  EXPECT_EQ(a.robust.alpha1, b.robust.alpha1);
  EXPECT_EQ(a.robust.phi.phi0, b.robust.phi.phi0);
  EXPECT_EQ(a.robust.phi.lambda_phi, b.robust.phi.lambda_phi);
  EXPECT_EQ(a.robust.K_tau_s, b.robust.K_tau_s);
  EXPECT_EQ(a.robust.epsilon1, b.robust.epsilon1);
  EXPECT_EQ(a.robust.epsilon2, b.robust.epsilon2);
  EXPECT_EQ(a.adaptation.kind, b.adaptation.kind);
  EXPECT_EQ(a.adaptation.Gamma, b.adaptation.Gamma);
  EXPECT_EQ(a.adaptation.beta_min, b.adaptation.beta_min);
  EXPECT_EQ(a.adaptation.beta_max, b.adaptation.beta_max);
  EXPECT_EQ(a.adaptation.Gamma_w, b.adaptation.Gamma_w);
  EXPECT_EQ(a.adaptation.beta_a, b.adaptation.beta_a);
  EXPECT_EQ(a.adaptation.delta_beta, b.adaptation.delta_beta);
  EXPECT_EQ(a.adaptation.gamma_beta, b.adaptation.gamma_beta);
  EXPECT_EQ(a.adaptation.epsilon3, b.adaptation.epsilon3);
  EXPECT_EQ(a.beta_nominal, b.beta_nominal);
  EXPECT_EQ(a.z0.has_value(), b.z0.has_value());
  if (a.z0 && b.z0) {
    EXPECT_EQ(*a.z0, *b.z0);
  }
}

void expect_same_options(const SimOptions& a, const SimOptions& b) {
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.T_f, b.T_f);
  EXPECT_EQ(a.delay, b.delay);
  EXPECT_EQ(a.record, b.record);
  EXPECT_EQ(a.q_bound, b.q_bound);
  EXPECT_EQ(a.q_dot_bound, b.q_dot_bound);
  EXPECT_EQ(a.integrator.stepper, b.integrator.stepper);
  EXPECT_EQ(a.integrator.substeps, b.integrator.substeps);
  EXPECT_EQ(a.integrator.abs_tol, b.integrator.abs_tol);
  EXPECT_EQ(a.integrator.rel_tol, b.integrator.rel_tol);
  EXPECT_EQ(a.integrator.max_steps_per_sample, b.integrator.max_steps_per_sample);
}

void expect_same_design(const ScaraDesign& a, const ScaraDesign& b) {
  EXPECT_EQ(a.h_f, b.h_f);
  EXPECT_EQ(a.m_p_hat0, b.m_p_hat0);
  EXPECT_EQ(a.m_p_min, b.m_p_min);
  EXPECT_EQ(a.m_p_max_box, b.m_p_max_box);
  EXPECT_EQ(a.beta_max, b.beta_max);
  EXPECT_EQ(a.k_i, b.k_i);
  EXPECT_EQ(a.k_p, b.k_p);
}

// The effects of the paper's simulation: all off.
void expect_no_effects(const PlantEffects<2>& e) {
  EXPECT_FALSE(e.friction.enabled());
  EXPECT_TRUE(e.disturbances.empty());
  EXPECT_FALSE(e.flexible_mode.enabled);
  EXPECT_FALSE(e.elasticity.enabled);
  EXPECT_FALSE(e.payload_step.has_value());
  EXPECT_FALSE(e.sensor.quantised());
  EXPECT_EQ(e.sensor.noise_std, Vec<2>::Zero());
  EXPECT_EQ(e.sensor.velocity, VelocitySource::exact);
  EXPECT_EQ(e.actuator.dac_bits, 0);
  EXPECT_TRUE(std::isinf(e.actuator.tau_max[0]) && std::isinf(e.actuator.tau_max[1]));
  EXPECT_EQ(e.seed, 0u);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The bad-input corpus: every file fails with an InputError containing its `# expect:` line.
TEST(ScenarioBad, CorpusFailsWithTheExpectedLocatedMessage) {
  const fs::path dir = source_dir / "tests" / "scenarios_bad";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 25u) << "the bad-input corpus in " << dir << " is missing or too small";
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::string text = read_file(f);
    const std::string tag = "# expect: ";
    ASSERT_TRUE(starts_with(text, tag)) << "first line must be '# expect: <substring>'";
    const std::string expect = text.substr(tag.size(), text.find('\n') - tag.size());
    // The expected substring names the file and a line.
    ASSERT_TRUE(located(expect, f.filename().string())) << expect;
    try {
      (void)load_scenario(f.string());
      ADD_FAILURE() << "parsed without error; expected: " << expect;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(expect), std::string::npos) << "message: " << msg << "\nexpected substring: " << expect;
      EXPECT_TRUE(located(msg, f.string())) << msg;
      // Located once: the expected text follows the path directly (no error wrapped twice).
      EXPECT_TRUE(starts_with(msg, (f.parent_path() / expect).string())) << msg;
      EXPECT_EQ(msg.find(f.filename().string(), f.string().size()), std::string::npos) << msg;
    }
  }
}

TEST(ScenarioBad, EmptyTextFails) {
  EXPECT_TRUE(starts_with(error_of("", "e.toml"), "e.toml:1: scenario.name = (missing): expected")) << error_of("", "e.toml");
  EXPECT_TRUE(starts_with(error_of("\n\n# only a comment\n", "e.toml"), "e.toml:1: scenario.name = (missing)"));
}

TEST(ScenarioBad, NoControllerFails) {
  EXPECT_TRUE(starts_with(error_of("[scenario]\nname = \"x\"\n", "n.toml"), "n.toml:1: controller = (missing)"));
}

TEST(ScenarioBad, FileThatCannotBeOpened) {
  const std::string path = "/nonexistent/dir/none.toml";
  try {
    (void)load_scenario(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(starts_with(e.what(), path + ": cannot open")) << e.what();
  }
  const std::string dir = (source_dir / "tests").string();
  try {
    (void)load_scenario(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(starts_with(e.what(), dir + ": cannot open")) << e.what();
  }
}

TEST(ScenarioBad, SyntaxErrorFormat) {
  const std::string msg = error_of("[scenario]\nname = \"x\"\nbroken = = 1\n", "s.toml");
  EXPECT_TRUE(starts_with(msg, "s.toml:3: TOML syntax: ")) << msg;
}

// toml++ 3.3 has undefined behaviour on some non-ASCII characters outside strings (see the
// parser); the parser rejects them first, and keeps them where TOML allows them.
TEST(ScenarioBad, NonAsciiOutsideStringsIsASyntaxError) {
  const std::string e1 = error_of("a = \xCE\xB2\n", "u.toml");
  EXPECT_TRUE(starts_with(e1, "u.toml:1: TOML syntax: a non-ASCII character outside a string or comment")) << e1;
  const std::string e2 = error_of("x = 1\n[\xC2\xA7]\n", "u.toml");
  EXPECT_TRUE(starts_with(e2, "u.toml:2: TOML syntax: a non-ASCII character")) << e2;
  // A multi-line string may end in up to five quotes; what follows is outside it.
  const std::string e3 = error_of("s = \"\"\"a\n\"\"\"\"\" \xC2\xA7\n", "u.toml");
  EXPECT_TRUE(starts_with(e3, "u.toml:2: TOML syntax: a non-ASCII character")) << e3;
  // A quote inside a bare value does not open a string (toml++ scans the value past it).
  for (const std::string bad : {"a = 1\"\xCE\xB2\"\n", "a = {b = [1, 2.\"\xCE\xB2\"]}\n", "# ]\nrho = 0\"wsT_\xEF\xB9\xBF# x\n",
                                "a = 12:00:00'\xCE\xB2'\n", "\"a\"\xCE\xB2 = 1\n"}) {
    const std::string e = error_of(bad, "u.toml");
    EXPECT_NE(e.find("TOML syntax: a non-ASCII character"), std::string::npos) << bad << ": " << e;
  }
  // In a multi-line basic string: after a backslash, and first after a line-ending backslash.
  for (const std::string bad : {"s = \"\"\"\\\xCE\x94\"\"\"\n", "s = \"\"\"a\\ \xCE\x94\"\"\"\n",
                                "[scenario]\ndescription = \"\"\"\\\n\n   \xC2\xA7\"\"\"\n", "\"\"\"\\\xCE\x94\"\"\" = 1\n"}) {
    const std::string e = error_of(bad, "u.toml");
    EXPECT_NE(e.find("TOML syntax: a non-ASCII character after a backslash in a multi-line string"), std::string::npos)
        << bad << ": " << e;
  }
  EXPECT_TRUE(starts_with(error_of("[scenario]\ndescription = \"\"\"\\\n\n   \xC2\xA7\"\"\"\n", "u.toml"), "u.toml:4: "));
  // A quoted key segment is a string.
  const std::string e4 = error_of("a.\"\xCE\xB2\" = 1\n", "u.toml");
  EXPECT_TRUE(starts_with(e4, "u.toml:1: a = (table): expected one of the tables")) << e4;

  const std::string text = "\xEF\xBB\xBF# \xCE\xA9 comment with a quote \"\n"
                           "[scenario] # \xE2\x80\x96\n"
                           "name = \"\xCE\xB2-case \\\" #\"\n"
                           "description = \"\"\"\\\n  x\xC2\xA7 \\\"\"\" '\xCE\xB2'\n\"\"\"\n"
                           "[[controller]]\n"
                           "preset = 'SASMC I'\n"
                           "name = '''\n\xCE\xA9'''\n";  // the newline after ''' is not part of it
  const Scenario s = parse_scenario(text, "u.toml");
  EXPECT_EQ(s.name, "\xCE\xB2-case \" #");
  EXPECT_EQ(s.description, "x\xC2\xA7 \"\"\" '\xCE\xB2'\n");
  EXPECT_EQ(s.controllers[0].name, "\xCE\xA9");  // a name may not hold a newline (Names tests)
}

TEST(ScenarioBad, FieldCarriesTheLocation) {
  try {
    (void)parse_scenario(std::string(minimal) + "\n[actuator]\ndelay = -1\n", "f.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "f.toml:8: actuator.delay");
    EXPECT_EQ(std::string(e.what()), "f.toml:8: actuator.delay = -1: expected an integer in [0, 1000] [samples]");
  }
}

TEST(ScenarioBad, FirstUnknownKeyInFileOrderIsReported) {
  const std::string msg = error_of("[scenario]\nname = \"x\"\nzzz = 1\naaa = 2\n", "k.toml");
  EXPECT_TRUE(starts_with(msg, "k.toml:3: scenario.zzz = 1: expected one of the keys of [scenario]: name, description"))
      << msg;
}

// ---------------------------------------------------------------------------------------------
// The paper's case as a file equals the built-in reference case.
TEST(ScenarioGood, PaperSimFileEqualsPaperSim) {
  const Scenario s = load_scenario((source_dir / "scenarios" / "paper-sim.toml").string());
  const PaperSim ref = paper_sim();
  EXPECT_EQ(s.name, "paper-sim");
  EXPECT_EQ(s.model, "scara2");
  EXPECT_EQ(s.trajectory, "paper");
  EXPECT_EQ(s.payload, ref.true_payload);
  expect_same_design(s.design, ref.design);
  expect_same_options(s.sim, ref.options);
  EXPECT_EQ(s.e0, Vec<2>::Zero());
  EXPECT_EQ(s.e0_dot, Vec<2>::Zero());
  expect_no_effects(s.effects);
  ASSERT_EQ(s.controllers.size(), ref.cases.size());
  const std::vector<std::string> names = {"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II", "SSMC II", "AC(i)", "AC(ii)"};
  for (std::size_t i = 0; i < ref.cases.size(); ++i) {
    EXPECT_EQ(s.controllers[i].name, names[i]);
    EXPECT_EQ(s.controllers[i].name, ref.cases[i].name);
    EXPECT_EQ(s.controllers[i].preset, ref.cases[i].name);
    EXPECT_EQ(s.controllers[i].gains, GainSet::simulation);
    expect_same_params(s.controllers[i].params, ref.cases[i].controller, names[i]);
  }
}

TEST(ScenarioGood, MinimalFileTakesEveryDefault) {
  const Scenario s = parse_scenario(minimal, "m.toml");
  const Scenario d;
  EXPECT_EQ(s.path, "m.toml");
  EXPECT_EQ(s.name, "m");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.payload, 0.0);
  expect_same_design(s.design, ScaraDesign{});
  expect_same_options(s.sim, SimOptions{});
  expect_no_effects(s.effects);
  EXPECT_EQ(s.effects.friction.velocity_band, d.effects.friction.velocity_band);
  EXPECT_EQ(s.effects.sensor.velocity_cutoff_hz, 100.0);
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].name, "SASMC I");
  expect_same_params(s.controllers[0].params, scara_preset("SASMC I", GainSet::simulation), "SASMC I");
}

// Every table once, every key set to a value other than its default.
TEST(ScenarioGood, EveryKeyIsRead) {
  const char* text = R"toml(
[scenario]
name = "all"
description = "every key"

[robot]
model = "scara2"
payload = 2.5

[payload_step]
time = 4.0
payload = 1.5

[design]
h_f = 5.0
m_p_hat0 = 3.0
m_p_min = -1.0
m_p_max = 8
beta_max = 7.5
k_i = 300
k_p = 35.0

[trajectory]
kind = "paper"

[initial]
e0 = [0.01, -0.02]
e0_dot = [0.1, 0.2]

[simulation]
T_f = 5
dt = 0.0005
mode = "continuous"
seed = 12345
q_bound = 50.0
q_dot_bound = 500

[integrator]
stepper = "dopri5"
abs_tol = 1e-9
rel_tol = 1e-8
max_steps_per_sample = 5000

[friction]
F_v = [1.2, 0.3]
F_c = [2, 0.5]
velocity_band = 0.02

[[disturbance]]
kind = "constant"
value = [1.0, -0.5]

[[disturbance]]
kind = "sinusoids"
sinusoids = [{amplitude = [1.0, 0.0], frequency_hz = 2.0, phase = 0.5},
             {amplitude = [0.0, 0.3], frequency_hz = 0}]

[[disturbance]]
kind = "random"
rms = [0.4, 0.1]
band_lo_hz = 0.5
band_hi_hz = 20
components = 64

[[disturbance]]
kind = "proportional"
coefficient = [-0.2, 0.1]

[[disturbance]]
kind = "worst_case"
rho = 0.8

[flexible_mode]
omega_f = 300.0
zeta_f = 0.02

[joint_elasticity]
motor_inertia = [0.5, 0.05]
stiffness = [2e4, 5e3]
damping = [2.0, 0.5]

[sensor]
counts_per_rev = 153600
noise_std = [1e-5, 2e-5]
velocity = "filtered_difference"
velocity_cutoff_hz = 80

[actuator]
tau_max = [245.0, 39.2]
dac_bits = 12
dac_full_scale = [250.0, 40.0]
delay = 2

[[controller]]
preset = "SASMC I"
name = "tuned"
gains = "experiment"
K_xi = [[40.0, 1.0], [1.0, 5.0]]
phi = 4.0
lambda_phi = 0.5
alpha1 = 0.02
Gamma = 7
h_f = 6.0
z0 = [0.1, -0.1]

[[controller]]
preset = "SASMC II"
K_xi = [310, 25]
K_tau_s = [[360.0, 0.0], [0.0, 45.0]]
epsilon1 = 2.0
epsilon2 = 0.25
phi = 15
adaptation = "continuous_modification"
gamma_beta = 50.0

[[controller]]
preset = "SSMC I(i)"
name = "ideal"
robust = "ideal"
epsilon = 0.5
adaptation = "gradient"

[[controller]]
preset = "SMC"
name = "plain"
robust = "none"
adaptation = "none"
)toml";
  const Scenario s = parse_scenario(text, "all.toml");
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.description, "every key");
  EXPECT_EQ(s.model, "scara2");
  EXPECT_EQ(s.payload, 2.5);
  ASSERT_TRUE(s.effects.payload_step.has_value());
  EXPECT_EQ(s.effects.payload_step->time, 4.0);
  EXPECT_EQ(s.effects.payload_step->payload, 1.5);
  EXPECT_EQ(s.design.h_f, 5.0);
  EXPECT_EQ(s.design.m_p_hat0, 3.0);
  EXPECT_EQ(s.design.m_p_min, -1.0);
  EXPECT_EQ(s.design.m_p_max_box, 8.0);
  EXPECT_EQ(s.design.beta_max, 7.5);
  EXPECT_EQ(s.design.k_i, 300.0);
  EXPECT_EQ(s.design.k_p, 35.0);
  EXPECT_EQ(s.trajectory, "paper");
  EXPECT_EQ(s.e0, Vec<2>(0.01, -0.02));
  EXPECT_EQ(s.e0_dot, Vec<2>(0.1, 0.2));
  EXPECT_EQ(s.sim.T_f, 5.0);
  EXPECT_EQ(s.sim.dt, 0.0005);
  EXPECT_EQ(s.sim.mode, LoopMode::continuous);
  EXPECT_EQ(s.effects.seed, 12345u);
  EXPECT_EQ(s.sim.q_bound, 50.0);
  EXPECT_EQ(s.sim.q_dot_bound, 500.0);
  EXPECT_EQ(s.sim.integrator.stepper, StepperKind::dopri5);
  EXPECT_EQ(s.sim.integrator.abs_tol, 1e-9);
  EXPECT_EQ(s.sim.integrator.rel_tol, 1e-8);
  EXPECT_EQ(s.sim.integrator.max_steps_per_sample, 5000);
  EXPECT_EQ(s.sim.delay, 2);
  EXPECT_EQ(s.effects.friction.F_v, Vec<2>(1.2, 0.3));
  EXPECT_EQ(s.effects.friction.F_c, Vec<2>(2.0, 0.5));
  EXPECT_EQ(s.effects.friction.velocity_band, 0.02);

  const auto& d = s.effects.disturbances;
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].kind, DisturbanceKind::constant);
  EXPECT_EQ(d[0].value, Vec<2>(1.0, -0.5));
  EXPECT_EQ(d[1].kind, DisturbanceKind::sinusoids);
  ASSERT_EQ(d[1].sinusoids.size(), 2u);
  EXPECT_EQ(d[1].sinusoids[0].amplitude, Vec<2>(1.0, 0.0));
  EXPECT_EQ(d[1].sinusoids[0].frequency_hz, 2.0);
  EXPECT_EQ(d[1].sinusoids[0].phase, 0.5);
  EXPECT_EQ(d[1].sinusoids[1].amplitude, Vec<2>(0.0, 0.3));
  EXPECT_EQ(d[1].sinusoids[1].frequency_hz, 0.0);
  EXPECT_EQ(d[1].sinusoids[1].phase, 0.0);
  EXPECT_EQ(d[2].kind, DisturbanceKind::random);
  EXPECT_EQ(d[2].rms, Vec<2>(0.4, 0.1));
  EXPECT_EQ(d[2].band_lo_hz, 0.5);
  EXPECT_EQ(d[2].band_hi_hz, 20.0);
  EXPECT_EQ(d[2].components, 64);
  EXPECT_EQ(d[3].kind, DisturbanceKind::proportional);
  EXPECT_EQ(d[3].coefficient, Vec<2>(-0.2, 0.1));
  EXPECT_EQ(d[4].kind, DisturbanceKind::worst_case);
  EXPECT_EQ(d[4].rho, 0.8);

  EXPECT_TRUE(s.effects.flexible_mode.enabled);
  EXPECT_EQ(s.effects.flexible_mode.omega_f, 300.0);
  EXPECT_EQ(s.effects.flexible_mode.zeta_f, 0.02);
  EXPECT_TRUE(s.effects.elasticity.enabled);
  EXPECT_EQ(s.effects.elasticity.motor_inertia, Vec<2>(0.5, 0.05));
  EXPECT_EQ(s.effects.elasticity.stiffness, Vec<2>(2e4, 5e3));
  EXPECT_EQ(s.effects.elasticity.damping, Vec<2>(2.0, 0.5));
  EXPECT_EQ(s.effects.sensor.counts_per_rev, 153600);
  EXPECT_EQ(s.effects.sensor.noise_std, Vec<2>(1e-5, 2e-5));
  EXPECT_EQ(s.effects.sensor.velocity, VelocitySource::filtered_difference);
  EXPECT_EQ(s.effects.sensor.velocity_cutoff_hz, 80.0);
  EXPECT_EQ(s.effects.actuator.tau_max, Vec<2>(245.0, 39.2));
  EXPECT_EQ(s.effects.actuator.dac_bits, 12);
  EXPECT_EQ(s.effects.actuator.dac_full_scale, Vec<2>(250.0, 40.0));

  ASSERT_EQ(s.controllers.size(), 4u);
  {  // every smoothing-1 override, on the experiment gains and the file's design
    const auto& c = s.controllers[0];
    EXPECT_EQ(c.name, "tuned");
    EXPECT_EQ(c.preset, "SASMC I");
    EXPECT_EQ(c.gains, GainSet::experiment);
    auto p = scara_preset("SASMC I", GainSet::experiment, s.design);
    p.K_xi << 40.0, 1.0, 1.0, 5.0;
    p.robust.phi = BoundaryLayer{4.0, 0.5};
    p.robust.alpha1 = 0.02;
    p.adaptation.Gamma(0, 0) = 7.0;
    p.robust.h_f = 6.0;
    p.z0 = Vec<2>(0.1, -0.1);
    expect_same_params(c.params, p, c.name);
    EXPECT_EQ(c.params.beta_nominal[3], 3.0);         // m̂_p(0) of [design]
    EXPECT_EQ(c.params.compensator.B_z(0, 0), 300.0);  // k_i of [design]
    EXPECT_EQ(c.params.robust.beta_max, 7.5);
  }
  {  // smoothing 2 overrides and the continuous modification (42)
    const auto& c = s.controllers[1];
    EXPECT_EQ(c.name, "SASMC II");  // default name: the preset
    EXPECT_EQ(c.gains, GainSet::simulation);
    auto p = scara_preset("SASMC II", GainSet::simulation, s.design);
    p.K_xi = Vec<2>(310, 25).asDiagonal();
    p.robust.K_tau_s = Vec<2>(360, 45).asDiagonal();
    p.robust.epsilon1 = 2.0;
    p.robust.epsilon2 = 0.25;
    p.robust.phi.phi0 = 15.0;
    use_continuous_modification(p, s.design, 50.0);
    expect_same_params(c.params, p, c.name);
    EXPECT_EQ(c.params.adaptation.kind, AdaptationKind::continuous_modification);
  }
  {  // kinds overridden: the ideal law (11) with the gradient law (27)
    const auto& c = s.controllers[2];
    EXPECT_EQ(c.params.robust.kind, RobustKind::ideal);
    EXPECT_EQ(c.params.robust.epsilon, 0.5);
    EXPECT_EQ(c.params.adaptation.kind, AdaptationKind::gradient);
  }
  {
    const auto& c = s.controllers[3];
    EXPECT_EQ(c.params.robust.kind, RobustKind::none);
    EXPECT_EQ(c.params.adaptation.kind, AdaptationKind::none);
  }
  // What the parser accepted passes the core's own checks.
  EXPECT_NO_THROW(s.sim.validate());
  EXPECT_NO_THROW(s.effects.validate());
}

TEST(ScenarioGood, IntegersAreAcceptedForReals) {
  const Scenario s = parse_scenario(std::string(minimal) + "\n[simulation]\nT_f = 10\ndt = 1\n[robot]\npayload = 3\n", "i.toml");
  EXPECT_EQ(s.sim.T_f, 10.0);
  EXPECT_EQ(s.sim.dt, 1.0);
  EXPECT_EQ(s.payload, 3.0);
}

TEST(ScenarioGood, RealsAreNotAcceptedForIntegers) {
  EXPECT_NE(error_of(std::string(minimal) + "\n[actuator]\ndelay = 1.0\n").find("t.toml:8: actuator.delay = 1.0: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(minimal) + "\n[sensor]\ncounts_per_rev = 1000.0\n").find("sensor.counts_per_rev = 1000.0"),
            std::string::npos);
}

TEST(ScenarioGood, DiagonalAndFullMatrixGains) {
  const Scenario s = parse_scenario(R"toml([scenario]
name = "g"
[[controller]]
preset = "AC(i)"
K_xi = [300, 20]
[[controller]]
preset = "AC(ii)"
K_xi = [[650, 0], [0, 60]]
)toml",
                                    "g.toml");
  EXPECT_EQ(s.controllers[0].params.K_xi, scara_preset("AC(i)", GainSet::simulation).K_xi);
  EXPECT_EQ(s.controllers[1].params.K_xi, scara_preset("AC(ii)", GainSet::simulation).K_xi);
}

TEST(ScenarioGood, ContinuousModificationOnANonAdaptivePreset) {
  const Scenario s = parse_scenario(R"toml([scenario]
name = "cm"
[[controller]]
preset = "SSMC I(i)"
adaptation = "continuous_modification"
gamma_beta = 10
)toml",
                                    "cm.toml");
  const auto& a = s.controllers[0].params.adaptation;
  EXPECT_EQ(a.kind, AdaptationKind::continuous_modification);
  EXPECT_EQ(a.gamma_beta, 10.0);
  EXPECT_DOUBLE_EQ(a.beta_a[0], 3.0);
}

TEST(ScenarioGood, SensorAndActuatorPartsAreIndependent) {
  const Scenario s = parse_scenario(std::string(minimal) + "\n[sensor]\nnoise_std = [1e-6, 1e-6]\n[actuator]\ntau_max = [10, 5]\n",
                                    "p.toml");
  EXPECT_FALSE(s.effects.sensor.quantised());
  EXPECT_EQ(s.effects.actuator.dac_bits, 0);
  EXPECT_EQ(s.effects.actuator.tau_max, Vec<2>(10, 5));
  EXPECT_EQ(s.sim.delay, 1);
}

TEST(ScenarioGood, FuzzSeedsAreHandled) {
  const fs::path dir = source_dir / "tests" / "fuzz" / "corpus";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++n;
    const std::string msg = error_of(read_file(e.path()), "seed.toml");
    EXPECT_TRUE(msg.empty() || located(msg, "seed.toml")) << e.path() << ": " << msg;
  }
  EXPECT_GT(n, 0u);
}

// ---------------------------------------------------------------------------------------------
// Properties.

// A non-negative real round-trips exactly; a negative one is an error at its line.
RC_GTEST_PROP(ScenarioProperty, PayloadRoundTripsOrFailsAtItsLine, ()) {
  const double v = *rc::gen::map(rc::gen::inRange(-1000000, 1000000), [](int i) { return i * 1e-3; });
  std::ostringstream os;
  os.precision(17);
  os << std::showpoint << v;
  const std::string text = std::string(minimal) + "\n[robot]\npayload = " + os.str() + "\n";
  if (v >= 0) {
    RC_ASSERT(parse_scenario(text, "r.toml").payload == v);
  } else {
    const std::string msg = error_of(text, "r.toml");
    RC_ASSERT(starts_with(msg, "r.toml:8: robot.payload = "));
    RC_ASSERT(msg.find("expected a finite number >= 0 [kg]") != std::string::npos);
  }
}

// Byte-level mutations of the paper's file: parsing either succeeds with a scenario that passes
// the core's checks, or throws an InputError whose message starts with "FILE:LINE: ". Nothing
// else escapes (the fuzzer, tests/fuzz/, does the same with coverage guidance).
// GCC 12 false positive, GCC bug 105329: -Wrestrict on the memcpy of libstdc++'s string replace,
// inlined from s = "literal" here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
RC_GTEST_PROP(ScenarioProperty, MutationsFailOnlyWithALocatedInputError, ()) {
  static const std::string base = read_file(source_dir / "scenarios" / "paper-sim.toml");
  std::string text = base;
  const int edits = *rc::gen::inRange(1, 6);
  static const std::string alphabet = "[]{}=,.\"'#\n -+0123456789eE_abcdefghijklmnopqrstuvwxyzACKSTx";
  for (int i = 0; i < edits; ++i) {
    const std::size_t pos = *rc::gen::inRange<std::size_t>(0, text.size());
    const char c = alphabet[*rc::gen::inRange<std::size_t>(0, alphabet.size())];
    switch (*rc::gen::inRange(0, 3)) {
      case 0: text[pos] = c; break;
      case 1: text.insert(pos, 1, c); break;
      default: text.erase(pos, *rc::gen::inRange<std::size_t>(1, 40)); break;
    }
    if (text.empty()) text = " ";
  }
  try {
    const Scenario s = parse_scenario(text, "mut.toml");
    RC_ASSERT(!s.controllers.empty());
    RC_ASSERT(!s.name.empty());
    s.sim.validate();
    s.effects.validate();
    for (const auto& c : s.controllers) c.params.validate();
  } catch (const InputError& e) {
    RC_ASSERT(located(e.what(), "mut.toml"));
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
