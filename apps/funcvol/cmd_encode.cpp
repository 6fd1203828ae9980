// funcvol encode INPUT -o OUT.fvol [--error 0.05] [--normalize max|range] [--norm h1|l2]
//                      [--stats FILE.csv|FILE.json] [--reproducible]
// Under mpirun (mpi_job.h) the ranks split the series at its forced mode-3 steps and rank 0 writes
// the one file (codec/distributed_encode).
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "funcvol/codec/distributed_encode.h"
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
  std::string input, out, stats, field, normalize = "range", norm = "h1", pframe_norm = "l2",
                                        temporal = "de", modes = "rate";
  double error = 0.05, alpha = 0.6;
  int gof = 16;
  std::uint32_t max_functions = 0;
  int coarse_levels = 0;
  std::string basis = "axis";
  std::uint32_t format_version = 4;
  double quant_budget = kDefaultQuantBudget;
  bool quant_budget_given = false;
  bool modes_given = false;
  bool reproducible = false;
  std::string assignment = "round-robin";
};

// One process (job == nullptr) or one rank of an MPI job: every rank opens the input and encodes
// its groups; only rank 0 checks and writes the outputs and prints.
void encode_command(const Args& args, MpiJob* job) {
  const bool root = !job || job->rank() == 0;
  EncodeOptions options;
  options.settings.e_th = args.error;
  options.settings.normalize = choice<Normalize>(args.normalize);
  options.settings.norm = choice<Norm>(args.norm);
  options.settings.pframe_norm = choice<Norm>(args.pframe_norm);
  options.settings.temporal = choice<Temporal>(args.temporal);
  // Older layouts keep the paper's rules unless asked (their files then match older funcvol's).
  options.settings.modes =
      args.modes_given || args.format_version >= 4 ? choice<Modes>(args.modes) : Modes::Paper;
  options.settings.alpha = args.alpha;
  options.settings.gof = args.gof;
  options.settings.max_functions = args.max_functions;
  options.settings.coarse_levels = args.coarse_levels;
  options.settings.basis = choice<Basis>(args.basis);
  // Versions 3 and 4 quantise (β = --quant-budget; 4 adds update frames); 1 and 2 store float32
  // parameters, 2 exactly for the oriented basis (docs/FORMAT.md).
  const bool oriented = options.settings.basis == Basis::Oriented;
  if (args.format_version == 1 && oriented)
    throw OptionError("format_version", "1 holds the axis basis only; use 2 for --basis oriented");
  if (args.format_version == 2 && !oriented)
    throw OptionError("format_version", "2 holds the oriented basis only; use 1 for --basis axis");
  const bool quantised = args.format_version >= 3;
  if (!quantised && args.quant_budget_given)
    throw OptionError("quant_budget",
                      "applies to format versions 3 and 4 only (formats 1 and 2 store "
                      "float32 parameters)");
  options.settings.quant_budget = quantised ? args.quant_budget : 0;
  if (quantised && !(args.quant_budget > 0))
    throw OptionError("quant_budget", "must be > 0 in format versions 3 and 4");
  options.settings.format_version = args.format_version;
  options.validate();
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
                   report.step, frame.stats.e_max_curr, args.error, report.fit.brief().c_str());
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
        "{}: {} of {} steps did not meet e_th = {} (function cap {}); the "
        "file is written, see the warnings above",
        args.out, summary.steps_over_threshold, summary.steps, args.error, args.max_functions));
}

}  // namespace

void add_encode(CLI::App& app, const Globals& globals) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("encode", "encode a series as Gaussian basis functions");
  sub->add_option("input", args->input,
                  ".pvd, series.json, a directory, a glob ('out_*.vtu') or one file")
      ->required();
  sub->add_option("-o,--output", args->out, "output .fvol file")->required();
  sub->add_option("--field", args->field, "array to encode; NAME:magnitude for a vector field");
  sub->add_option("-e,--error", args->error, "e_th: max error allowed on every point, relative")
      ->capture_default_str();
  sub->add_option("--normalize", args->normalize,
                  "errors relative to: max (paper: the step's max value) or range (max − min, "
                  "with a per-frame offset)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Normalize>()));
  sub->add_option("--norm", args->norm, "LM cost: h1 (paper Eq. 8) or l2")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Norm>()));
  sub->add_option("--pframe-norm", args->pframe_norm,
                  "LM cost of P-frame (mode 1) residual fits: l2 (fewer functions on data with "
                  "jumps) or h1")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Norm>()));
  sub->add_option("--temporal", args->temporal,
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
  sub->add_option("--alpha", args->alpha, "α: P-frame when e_RMS^prev < α·e_th (mode 1)")
      ->capture_default_str();
  sub->add_option("--gof", args->gof, "group of frames: mode 3 (I-frame) at every GOF-th step")
      ->capture_default_str();
  sub->add_option("--max-functions", args->max_functions,
                  "cap per step (0 = number of points); hitting it fails the step loudly");
  sub->add_option("--coarse-to-fine", args->coarse_levels,
                  "I-frames: fit every 2^L-th grid point per axis first, then each finer level "
                  "(smooth fields: faster and fewer functions; fields with jumps: faster, more)")
      ->capture_default_str()
      ->check(CLI::Range(0, 6));
  sub->add_option("--basis", args->basis,
                  "axis: axis-aligned ellipsoids (paper §3.3); oriented: ellipsoids of any "
                  "orientation, 10 parameters fitted (fewer functions where features are not "
                  "axis-aligned)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<Basis>()));
  sub->add_option("--format-version", args->format_version,
                  "4: quantised, range-coded functions with update and skip frames (smallest "
                  "files); 3: the same without update frames; 1 (axis) or 2 (oriented): float32 "
                  "parameters, readable by funcvol 0.1")
      ->capture_default_str()
      ->check(CLI::Range(1, 4));
  sub->add_option("--quant-budget", args->quant_budget,
                  "β, formats 3–4: quantising one function may cost at most β·e_th in e_max; later "
                  "functions correct it (larger: fewer bytes per function, more functions)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--stats", args->stats, "write per-step statistics (.csv or .json)");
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
    args->quant_budget_given = sub->count("--quant-budget") > 0;
    args->modes_given = sub->count("--modes") > 0;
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
