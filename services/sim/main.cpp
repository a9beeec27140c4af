// softloop-sim: offline PCS simulation of a rod model (library: common/sim/offline.hpp).
//   softloop-sim --model M.pbtxt [--inputs tensions.csv] [--step "T0,T1,T2@t0"] [--duration S] [--dt-out S]
//                [--dynamics second|first] [--method bdf|esdirk|rosenbrock_w|ida|rodas] [--initial rest|straight|FILE]
//                [--rates]
//                [--statics --tensions T0,T1,...] [--rel-tol R] [--abs-tol A] [--rate-abs-tol A] --out traj.csv
// The last line on stdout is a one-line JSON summary; errors go to stderr with a non-zero exit.
#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "rod/model.hpp"
#include "sim/offline.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>

int main(int argc, char** argv) {
  using namespace softloop;
  CLI::App cli{"softloop-sim: offline PCS Cosserat simulation; writes the tip trajectory as CSV"};
  sim::OfflineOptions o;
  std::string inputs, step, tensions, level = "info";
  cli.add_option("--model", o.model_path, "rod model file (Protobuf text, idl/rod_model.proto)")->required();
  cli.add_option("--out", o.out_path, "output CSV: t,x,y,z,qw,qx,qy,qz,T0..,q0..")->required();
  auto* in_opt = cli.add_option("--inputs", inputs, "tension CSV with header t,T0,T1,... (zero-order hold)");
  auto* step_opt = cli.add_option("--step", step, "step input \"T0,T1,...@t0\": zero before t0 [N, s]");
  cli.add_option("--duration", o.duration, "simulated time [s] (default 5)");
  cli.add_option("--dt-out", o.dt_out, "output period [s] (default 0.01)");
  cli.add_option("--dynamics", o.dynamics, "second (M q'' + ...) or first (M, C dropped)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, sim::Dynamics>{
          {"second", sim::Dynamics::second_order}, {"first", sim::Dynamics::first_order}}));
  cli.add_option("--method", o.method,
                 "integrator: bdf (CVODE, the default), esdirk (ARKODE ESDIRK436), rosenbrock_w (ROS34PW2), ida "
                 "(IDA on the first-order model's residual) or rodas (RODASPR2 on the same); ida and rodas with "
                 "--dynamics first only")
      ->transform(CLI::CheckedTransformer(sim::method_names()));
  cli.add_option("--initial", o.initial,
                 "initial state: rest (unloaded equilibrium, default), straight (xi = xi*, at rest), or a CSV "
                 "from an earlier run (its last row's q0.. and, if present, qd0.. columns)");
  cli.add_flag("--rates", o.rates, "also write the strain rates qd0.. [1/s] (a file --initial can restart from)");
  cli.add_option("--rel-tol", o.rel_tol, "relative tolerance (default 1e-4)");
  cli.add_option("--abs-tol", o.abs_tol, "absolute tolerance of the strains (default 1e-6)");
  cli.add_option("--rate-abs-tol", o.rate_abs_tol, "absolute tolerance of the strain rates (default 1e4 x --abs-tol)");
  cli.add_flag("--statics", o.statics, "solve the static equilibrium for --tensions and write one row");
  auto* t_opt = cli.add_option("--tensions", tensions, "tensions for --statics \"T0,T1,...\" [N]");
  app::add_log_level_option(cli, level);
  CLI11_PARSE(cli, argc, argv);
  try {
    app::init_logging("softloop-sim", level);
    app::install_stop_handlers();
    o.should_stop = app::stop_requested;
    if (*in_opt) o.inputs_path = inputs;
    if (*step_opt) o.step = step;
    if (*t_opt) o.tensions = tensions;
    const sim::OfflineSummary s = sim::run_offline(o);
    spdlog::info("{}: {} rows, {:.3f} s simulated in {:.3f} s", s.out, s.rows, s.sim_seconds, s.wall_seconds);
    if (s.rows_outside_domain > 0)
      spdlog::warn("{} of {} rows are outside the model's strain domain, the first at {}; the physics is not valid "
                   "there (rows_outside_domain)", s.rows_outside_domain, s.rows, s.first_outside);
    std::cout << sim::to_json(s) << std::endl;
    return 0;
  } catch (const rod::ConfigError& e) {
    std::cerr << "softloop-sim: " << e.what() << std::endl;
  } catch (const sim::InputError& e) {
    std::cerr << "softloop-sim: " << e.what() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "softloop-sim: " << e.what() << std::endl;
  }
  return 1;
}
