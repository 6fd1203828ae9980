// funcvol encode INPUT -o OUT.fvol [--error 0.05] [--abs E] [--normalize max|range] [--norm h1|l2]
//                      [--axis-scale SX,SY,SZ] [--stats FILE.csv|FILE.json] [--reproducible]
// Warnings (axes in different units, steps over the bound) go to stderr; the summary line to
// stdout.
// Under mpirun (mpi_job.h) the ranks split the series at its forced mode-3 steps and rank 0 writes
// the one file (codec/distributed_encode).
#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "funcvol/codec/distributed_encode.h"
#include "funcvol/codec/encode_request.h"
#include "funcvol/codec/encoder.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/point_files.h"
#include "funcvol/io/series_reader.h"
#include "mpi_job.h"
#include "progress.h"
#include "stats_table.h"

namespace funcvol::cli {

namespace {

struct Args {
  bool force = false;
  std::string input, out, stats, field;
  EncodeRequest request;  // the encoder's options, checked in one place (codec/encode_request.h)
  std::string modes = "rate";
  double error = 0.05, abs_error = 0;
  double quant_budget = kDefaultQuantBudget;
  bool no_code_economy = false;
  bool no_smooth_iframes = false;
  std::array<double, 3> axis_scale{1, 1, 1};
  bool reproducible = false;
  std::string assignment = "round-robin";
};

// One process (job == nullptr) or one rank of an MPI job: every rank opens the input and encodes
// its groups; only rank 0 checks and writes the outputs and prints.
void encode_command(const Args& args, MpiJob* job) {
  const bool root = !job || job->rank() == 0;
  const EncodeOptions options = args.request.options();
  if (!args.stats.empty() && !stats_format_known(args.stats))
    throw Error(args.stats + ": --stats must end in .csv or .json");
  // Refuse before any work if an output exists (rank 0 writes them).
  if (root) {
    refuse_existing(args.out, args.force);
    refuse_existing(args.stats, args.force);
  }
  auto series = open_series(args.input, ReadOptions{args.field});
  if (root) {
    std::vector<std::string> inputs = series->input_files();
    inputs.push_back(args.input);
    check_outputs({args.out, args.stats}, inputs, args.force);
  }
  std::unique_ptr<ContainerWriter> writer;
  std::vector<StatsRow> rows;
  Progress progress("encode", root ? series->step_count() : 0);
  EncodeCallbacks callbacks;
  callbacks.begin = [&](const SequenceInfo& info) {
    SequenceInfo i = info;
    i.field = args.field.empty() ? series->field_name() : args.field;
    writer = std::make_unique<ContainerWriter>(args.out, i, args.force);
  };
  callbacks.warning = [&](const std::string& w) {
    if (root) std::fprintf(stderr, "\rfuncvol: warning: %s\n", w.c_str());
  };
  std::size_t done = 0;
  callbacks.frame = [&](const Frame& frame, const StepReport& report) {
    const std::uint64_t before = writer->bytes_written();
    if (args.reproducible) {
      Frame untimed = frame;
      untimed.stats.seconds = 0;
      writer->write_frame(untimed);
    } else {
      writer->write_frame(frame);
    }
    rows.push_back(StatsRow{report.step, frame, report.fit, writer->bytes_written() - before});
    if (!frame.stats.met_threshold)
      std::fprintf(stderr, "\rfuncvol: warning: step %zu: e_max %.4g ≥ e_th %.4g (%s)\n",
                   report.step, frame.stats.e_max_curr, report.e_th, report.fit.brief().c_str());
    progress.update(++done, fmt::format("{} functions", frame.functions.size()));
  };
  DistributedOptions distributed;
  distributed.assignment = choice<GroupAssignment>(args.assignment);
  const EncodeSummary summary =
      job ? encode_series_distributed(*series, options, callbacks, *job, distributed).summary
          : encode_series(*series, options, callbacks);
  if (!root) return;
  writer->finish();
  progress.done();
  const std::string line = summary.brief(writer->bytes_written());
  if (!args.stats.empty()) write_stats(args.stats, rows, line, args.force);
  std::printf("%s\n", line.c_str());
  if (summary.steps_over_threshold > 0)
    throw Error(fmt::format(
        "{}: {} of {} steps did not meet {} (function cap {}); the "
        "file is written, see the warnings above",
        args.out, summary.steps_over_threshold, summary.steps, options.settings.bound_text(),
        args.request.max_functions ? std::to_string(args.request.max_functions)
                                   : std::string("one per point")));
}

}  // namespace

void add_encode(CLI::App& app, const Globals& globals) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("encode", "encode a series as Gaussian basis functions");
  sub->add_option("input", args->input,
                  ".pvd, series.json, a directory, a glob ('out_*.vtu') or one file")
      ->required();
  sub->add_option("-o,--output", args->out, "output .fvol file")->required();
  sub->add_option(
      "--field", args->field,
      "array to encode; NAME:magnitude for a vector field (default: the first point-data "
      "array, else the first cell-data array; CSV: the first column not x, y, z, t)");
  sub->add_option("-e,--error", args->error,
                  "e_th: max error allowed on every point, relative to the step's value scale "
                  "(--normalize); with --abs only when given")
      ->capture_default_str();
  sub->add_option("--abs", args->abs_error,
                  "max |decoded − input| allowed on every point, in the data's units (as zfp's "
                  "and SZ's absolute bound); with --error, both hold (default: none)");
  sub->add_option("--normalize", args->request.normalize,
                  "errors relative to: max (paper: the step's max value) or range (max − min, "
                  "with a per-frame offset)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Normalize>()));
  sub->add_option("--norm", args->request.norm, "LM cost: h1 (paper Eq. 8) or l2")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Norm>()));
  sub->add_option("--pframe-norm", args->request.pframe_norm,
                  "LM cost of P-frame (mode 1) residual fits: l2 (fewer functions on data with "
                  "jumps) or h1")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Norm>()));
  sub->add_option("--temporal", args->request.temporal,
                  "de: time-dependent encoding, I- and P-frames (paper §3.2); ie: every step "
                  "independently (mode 3)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Temporal>()));
  sub->add_option("--modes", args->modes,
                  "DE's choice per step: rate (the frame of fewest bytes that meets e_th: skip, "
                  "update, residual or independent) or paper (the paper's rules, modes 1–3); "
                  "paper is the default with --format-version 1–3")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Modes>()));
  sub->add_option("--alpha", args->request.alpha, "α: P-frame when e_RMS^prev < α·e_th (mode 1)")
      ->capture_default_str();
  sub->add_option("--gof", args->request.gof,
                  "group of frames: mode 3 (I-frame) at every GOF-th step")
      ->capture_default_str();
  sub->add_option("--max-functions", args->request.max_functions,
                  "cap per step (0 = number of points); hitting it fails the step loudly")
      ->capture_default_str();
  sub->add_option("--coarse-to-fine", args->request.coarse_levels,
                  "I-frames: fit every 2^L-th grid point per axis first, then each finer level "
                  "(smooth fields: faster and fewer functions; fields with jumps: faster, more)")
      ->capture_default_str()
      ->check(CLI::Range(0, 6));
  sub->add_option("--basis", args->request.basis,
                  "axis: axis-aligned ellipsoids (paper §3.3); oriented: ellipsoids of any "
                  "orientation, 10 parameters fitted (fewer functions where features are not "
                  "axis-aligned)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Basis>()));
  sub->add_option(
         "--format-version", args->request.format_version,
         "default 9: as 8 (oriented) or 7 (axis) with a P-frame's statistics stored as "
         "differences from the frame before's. 8: as 7 with the oriented basis's "
         "rotations and centres on coarser steps that keep the same bound (oriented "
         "only; readable by funcvol 0.8); 7: quantised, range-coded functions with update and "
         "skip frames, coded within each group of frames, one section per group (readable by "
         "funcvol 0.7); 6: the same with a section per frame, readable by funcvol 0.6; 4: frame "
         "by frame, readable by funcvol 0.3–0.5 (5 with --axis-scale: 4 with axis weights); 3: "
         "without update frames; 1 (axis) or 2 (oriented): float32 parameters, readable "
         "by funcvol 0.1")
      ->check(CLI::Range(1, 9));
  sub->add_option("--axis-scale", args->axis_scale,
                  "SX,SY,SZ: weigh the axes before fitting, for axes in different units "
                  "(longitude, latitude in degrees, depth in metres: e.g. 1,1,0.01); stored in "
                  "the file and applied by every decoder and renderer (which show the weighted "
                  "box). Default: 1,1,1, and the encoder warns when the samples' spacing differs "
                  ">10× between axes")
      ->delimiter(',');
  sub->add_option("--min-points-per-function", args->request.min_points_per_function,
                  fmt::format("stop with an error when a step needs more than one function per "
                              "this many points (and more than {}), naming the likely cause; 0: "
                              "never",
                              EncodeOptions{}.min_guarded_functions))
      ->capture_default_str();
  sub->add_option("--quant-budget", args->quant_budget,
                  fmt::format("β, formats 3–9: quantising one function may cost at most β·e_th "
                              "in e_max; later functions correct it (larger: fewer bytes per "
                              "function, more functions). Default: {} for the axis basis, {} for "
                              "the oriented basis",
                              kDefaultQuantBudget, kDefaultOrientedQuantBudget))
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--no-code-economy", args->no_code_economy,
                "formats 3–9: keep every function's nearest codes instead of moving them to "
                "cheaper ones where the error bound allows (larger files; for comparison)");
  sub->add_flag("--no-smooth-iframes", args->no_smooth_iframes,
                "fit I-frames to their step alone: without it, a few small functions make an "
                "I-frame's error continue the step before's where they differ most, and an "
                "I-frame re-optimises the step before's functions where that jumps less for at "
                "most 25 % more bytes, so the field does not jump at group boundaries (not with "
                "several MPI ranks, which encode groups apart: there, as this flag)");
  sub->add_option("--stats", args->stats,
                  "write per-step statistics (.csv or .json; default: none)");
  sub->add_flag("--reproducible", args->reproducible,
                "store 0 as each step's encode time in the file, so that the same input gives the "
                "same bytes (any --threads, any number of MPI ranks); --stats keeps the times");
  sub->add_option("--mpi-assign", args->assignment,
                  "under mpirun: groups of GOF steps to ranks round-robin (less buffering on rank "
                  "0) or in contiguous blocks")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<GroupAssignment>()));
  sub->add_flag("-f,--force", args->force, "overwrite existing outputs");
  sub->callback([args, &globals, sub] {
    if (sub->count("--quant-budget") > 0) args->request.quant_budget = args->quant_budget;
    args->request.economise_codes = !args->no_code_economy;
    args->request.smooth_iframes = !args->no_smooth_iframes;
    if (sub->count("--error") > 0) args->request.error = args->error;
    if (sub->count("--abs") > 0) args->request.abs_error = args->abs_error;
    if (sub->count("--modes") > 0) args->request.modes = args->modes;
    if (sub->count("--axis-scale") > 0) args->request.axis_scale = args->axis_scale;
    // Join the MPI job first: every rank must reach the same collective steps. A failure on a
    // worker goes to rank 0, which prints it and ends the job (no rank writes anything but 0).
    std::unique_ptr<MpiJob> job = join_mpi_job();
    if (!job || job->size() == 1) return encode_command(*args, nullptr);
    try {
      encode_command(*args, job.get());
      job->barrier();
    } catch (const std::exception& e) {
      if (job->rank() != 0) {
        report_worker_error(*job, e.what());
        job->wait_for_abort();
      }
      std::fprintf(stderr, "funcvol: %s\n", e.what());
      job->abort(1);
    }
  });
}

}  // namespace funcvol::cli
