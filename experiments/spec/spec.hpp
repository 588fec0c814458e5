#pragma once
// The typed form of an experiment description (one struct per YAML section,
// defaults and units in the member comments). docs/experiments.md documents
// every key; parse_spec.hpp turns YAML into these structs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/circle_scan.hpp"
#include "sim/detector.hpp"
#include "sim/grid_scan.hpp"
#include "sim/noise.hpp"
#include "sim/polariser.hpp"
#include "sim/sample_flags.hpp"

namespace mm::exp {

// One entry of scan.detectors: where the detector looks and, where given,
// its own noise (the noise section's value otherwise).
struct DetectorSpec {
  sim::Detector pointing;                // offset from the boresight and polariser angle
  std::optional<double> sigma2_k2;       // white-noise variance per sample, K²
  std::optional<double> fknee_hz;        // knee frequency, Hz (in place of noise.fknee_hz's list)
  std::optional<double> alpha;           // slope of the 1/f part
  std::optional<double> fmin_hz;         // flattening frequency, Hz
};

struct ScanSpec {
  std::string type = "grid";                   // grid (case 1) | small_circles (case 2) | big_circles (case 3)
  sim::Polariser polariser = sim::Polariser::fast;
  int nside = 256;                             // map resolution
  double sample_rate_hz = 50.0;                // samples per second
  sim::GridScanParams grid;                    // type grid; its nside and rate mirror the two above
  sim::CircleScanParams circles;               // the circle types; its nside mirrors the one above
  sim::FlagParams flags;                       // scan.flags: simulated glitches and cuts (none by default)
  // scan.detectors: the focal plane, one detector after another in the TOD
  // (experiments/run/make_scan.hpp); by default one detector at the boresight.
  std::vector<DetectorSpec> detectors{DetectorSpec{}};
};

// How the knee frequencies of noise.fknee_hz are given out to the
// stationary intervals (experiments/spec/knee_frequencies.hpp).
enum class FkneeCycle { interval, circle_and_repetition };

struct NoiseSpec {
  bool enabled = true;        // add noise to the TOD
  double sigma2_k2 = 8.8e-10; // white-noise variance per sample, K²
  double fknee_hz = 1.0;      // knee frequency, Hz; 0 gives white noise
  double alpha = 2.0;         // slope of the 1/f part (sim/noise.hpp), the paper's 2 by default
  double fmin_hz = 0.0;       // below it the 1/f part flattens; 0: never
  // Knee frequencies alternating over the stationary intervals (interval j
  // gets fknee_list[j mod size]); a single value when fknee_hz is a number.
  std::vector<double> fknee_list{1.0};
  FkneeCycle fknee_cycle = FkneeCycle::interval;  // noise.fknee_cycle
  uint64_t realisation = 0;   // noise realisation index (Monte-Carlo)
  int realisations = 1;       // right-hand sides solved on the same A: realisation, realisation + 1, …
};

// The realisation key of the "previous system" an a posteriori coarse space is
// extracted from: 2⁴⁰ + noise.realisation, far from any Monte-Carlo index,
// so never one of the solved ones.
constexpr uint64_t kPriorRealisation = uint64_t{1} << 40;

struct SkySpec {
  bool enabled = true;                               // add the CMB signal P x to the TOD
  std::string cl_file = "data/FFP10_wdipole_lensedCls.dat";  // CAMB D_ℓ table, relative to the repository
  int nside = 512;                                   // resolution the sky is drawn at
  int lmax = 0;                                      // 0: 2·nside
  double fwhm_arcmin = 10.0;                         // Gaussian beam
  uint64_t seed = 0;                                 // 0: the experiment's seed
};

struct SolverSpec {
  // Z_D from a Krylov run on a "previous system" (a_posteriori, a_posteriori_cg).
  bool a_posteriori() const { return coarse_space == "a_posteriori" || coarse_space == "a_posteriori_cg"; }
  // a_posteriori_restart: each solve harvests its own Z_D (solver/deflated_restart.hpp).
  bool harvests() const { return preconditioner == "two_level" && coarse_space == "a_posteriori_restart"; }
  // A Monte-Carlo series of `realisations` whose Z_D comes from its own first
  // (M_BD) solve: a_posteriori_cg with series_prior first_solve.
  bool z_from_first_solve(int realisations) const {
    return coarse_space == "a_posteriori_cg" && realisations > 1 && series_prior == "first_solve";
  }

  std::string preconditioner = "bd";  // none (plain CG) | bd | two_level
  std::string coarse_space = "none";  // two_level: a_priori | a_posteriori | a_posteriori_cg | a_posteriori_restart
  int rank = 0;                       // a_priori: interval groups (0 = one per interval); a posteriori: cap on dim Z (0 = none)
  double eps_tol = 0.2;               // a posteriori: keep Ritz values below this
  std::string variant = "adef2";      // adef2 | adef1 (the paper's eq. 2; can stall, docs/two_level.md)
  std::string coarse_storage = "auto";  // auto | float32 | float64: how C and a dense Z are held for the application
                                       // (auto: by the rounding error bound, two_level.hpp)
  std::string start = "deflated";     // two_level: deflated (x₀ = Z E⁻¹ Zᵀ b) | zero (x₀ = 0, the paper's)
  std::string a_priori_columns = "auto";  // a_priori: hit_fractions (the paper's Z_S) | binned (M_BD Pᵀ D 1_g) |
                                          // auto (binned where Z_S's columns are dependent)
  int krylov_steps = 500;             // a_posteriori: most Arnoldi steps of the prior solve
  bool az_from_krylov = true;         // a posteriori: A Z_D from the Krylov basis' own products (one more pixel
                                      // vector per basis vector held) instead of dim Z new A-products
  std::string prior_vectors = "kept";  // a_posteriori_cg: kept (its prior's Lanczos vectors held, one pixel vector per
                                       // iteration, two with az_from_krylov) | regenerated (a second, identical solve
                                       // regenerates them and Z_D = V Y is accumulated: dim Z vectors held; T_m's pairs)
  int harvest_iterations = 100;       // a_posteriori_restart: M_BD iterations before Z_D is harvested and PCG restarted
  // a_posteriori_cg in a series (noise.realisations > 1): after each of the
  // first refine_solves two-level solves, Z_D is replaced by the Ritz vectors
  // of span{Z_D, that solve's search directions} (two pixel vectors per
  // iteration held during those solves; no A-product). 0: Z_D stays the first solve's.
  int refine_solves = 0;
  // a_posteriori_cg in a series: where Z_D comes from. first_solve: the
  // series' first solve (with M_BD, to tolerance); noise: a prior M_BD solve
  // of a noise-only right-hand side to prior_tolerance, made before the
  // series, whose every realisation is then solved two-level.
  std::string series_prior = "first_solve";
  double reference_tolerance = 0;     // > 0: also solve with M_BD to this tolerance and report the map error against it
  double tolerance = 1e-6;            // stop on ‖b − A x‖/‖b‖ below this
  double prior_tolerance = 0;         // a_posteriori_cg: its prior PCG solve stops below this; 0: tolerance / 3
  int max_iterations = 1000;
  int stagnation_window = 0;          // stop when the best residual fell < 1 % over this many iterations; 0: never (default:
                                      // M_BD's plateaus go hundreds of iterations without progress, then converge)
  int lambda_t = 8192;                // half bandwidth of N⁻¹, samples
  bool apodize = false;               // Gaussian apodization of the N⁻¹ rows
  double rcond_threshold = 1e-3;      // pixels whose 3×3 block has rcond below this are excluded
  int fft_block = 0;                  // overlap-save FFT length, 0 = automatic
  std::string fft_planning = "estimate";  // estimate | measure | patient
  std::string fft_wisdom;             // FFTW wisdom file ("" = none)
  int threads = 0;                    // OpenMP threads per process; 0 = auto (experiments/spec/thread_count.hpp)
};

struct OutputSpec {
  bool plots = true;       // draw PNG plots with gnuplot
  int spectrum_steps = 0;  // > 0: Arnoldi steps on M A per run for its extreme eigenvalues (spectrum.tsv)
  bool maps = false;       // write each solved map as HEALPix FITS (run<k>_map.fits)
  bool products = false;   // and its products as further columns of that file (map_products.hpp); implies maps
};

// input: a problem read from an export directory (docs/data_format.md)
// instead of simulated. Everything but `dir` comes from its manifest.yaml,
// read and checked (with every array's header) when the experiment is parsed.
struct InputSpec {
  std::string dir;              // "" : no input, simulate
  std::string manifest;         // dir/manifest.yaml
  std::string manifest_text;    // its bytes when read: a re-export meanwhile changes them
  int nside = 0;                // HEALPix resolution of the pixel indices, RING
  int n_stokes = 3;             // 3: stokes IQU; 1: stokes I
  double sample_rate_hz = 0;    // Hz, informational (0: not given)
  int lambda_t = 0;             // N⁻¹ rows have lambda_t + 1 lags
  std::string units = "K_CMB";  // of tod and sky
  std::size_t samples = 0;      // length of the TOD
  std::size_t intervals = 0;    // stationary intervals
  // The arrays' paths (dir joined); sky is empty when the manifest has none.
  std::string pixels, weights, tod, interval_file, ninv_rows, sky;
  // input.noise_fit: a table of `mapmaker fit-noise` (experiments/modes/noise_fit_table.hpp).
  // Given, N⁻¹ is built from these models with solver.lambda_t and apodize,
  // in place of ninv_rows.npy; noise_fit_text is the table as read.
  std::string noise_fit, noise_fit_text;
  std::vector<sim::NoiseParams> noise_models;  // (intervals)

  bool enabled() const { return !dir.empty(); }
};

// One solver run: everything needed to simulate and solve, sweep applied.
struct RunSpec {
  int index = 0;                     // 1-based position in the sweep
  std::string label;                 // what the sweep set, e.g. "noise.fknee_hz=0.5"
  uint64_t seed = 1;                 // master seed of the experiment
  ScanSpec scan;
  NoiseSpec noise;
  SkySpec sky;
  SolverSpec solver;
  InputSpec input;                   // enabled: scan, noise and sky are not simulated but read
};

struct ExperimentSpec {
  std::string name;          // results go to results/<name>/ unless --out
  std::string description;
  // solve: simulate and solve every run. sizes: only count each run's samples,
  // intervals and observed pixels (no TOD is allocated) into table1.tsv,
  // beside the paper's table 1. inputs: draw each run's hit map, N⁻¹ row and
  // (first run) sky, the paper's figure 2. noise_filter: each run's band-limited
  // N⁻¹ row and the inverse spectrum it implies, the paper's figure 11.
  std::string mode = "solve";
  std::string source_file;   // the YAML file read
  std::string resolved_yaml; // the description as run: the file's tree with the --set overrides applied
  OutputSpec output;
  // mpi.groups: under mpirun the processes split into this many groups, each
  // solving its share of the sweep's runs and of each Monte-Carlo series'
  // realisations; results do not depend on it (experiments/run/runner.cpp).
  int mpi_groups = 1;
  std::vector<std::string> swept_keys;
  std::vector<RunSpec> runs;  // the sweep's cartesian product, first key slowest
};

}  // namespace mm::exp
