#include "experiments/io/problem_import.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include "experiments/io/input_file.hpp"
#include "experiments/io/npy_file.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/time_domain_arrays.hpp"
#include "experiments/run/validate_problem.hpp"
#include "experiments/spec/yaml_section.hpp"
#include "experiments/spec/yaml_tree.hpp"
#include "sim/scan.hpp"
#include "solver/pointing_builder.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

constexpr int kFormatVersion = 1;

std::string shape_list(const std::vector<std::size_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// One entry of `arrays`: {file, dtype, shape}, checked against the file's own header.
struct ArrayEntry {
  std::string path;
  NpyHeader header;
};

ArrayEntry read_array_entry(YamlSection& arrays, const std::string& name, const std::string& dir,
                            const std::vector<std::string>& dtypes) {
  YamlSection a = arrays.section(name);
  const std::string file = a.get<std::string>("file", "");
  if (file.empty()) a.fail("file", "missing: the .npy file of " + name + ", relative to the manifest");
  ArrayEntry e;
  e.path = (fs::path(dir) / file).string();
  if (!fs::exists(e.path)) a.fail("file", "file not found: " + e.path);
  try {
    e.header = read_npy_header(e.path);
  } catch (const NpyError& err) {
    a.fail("file", err.what());
  }
  const std::string descr = to_descr(e.header.type);
  const std::string dtype = a.get<std::string>("dtype", "");
  if (dtype != descr) a.fail("dtype", "manifest says \"" + dtype + "\", " + file + " holds " + descr);
  bool allowed = false;
  std::string list;
  for (const auto& d : dtypes) {
    allowed = allowed || d == descr;
    list += (list.empty() ? "" : " | ") + d;
  }
  if (!allowed) a.fail("dtype", "expected " + list + ", got " + descr);
  const YAML::Node shape = a.raw("shape");
  std::vector<std::size_t> listed;
  bool ok = shape.IsSequence();
  if (ok)
    for (const auto& v : shape) {
      try {
        if (!v.IsScalar() || v.Scalar().empty() || v.Scalar()[0] == '-') throw YAML::BadConversion(v.Mark());
        listed.push_back(v.as<std::size_t>());
      } catch (const YAML::BadConversion&) {
        ok = false;
      }
    }
  if (!ok) a.fail("shape", "expected a list of sizes, e.g. [48000, 3]");
  if (listed != e.header.shape)
    a.fail("shape", "manifest says " + shape_list(listed) + ", " + file + " holds " + shape_list(e.header.shape));
  a.finish();
  return e;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// An export is swapped in whole (output_staging.hpp), but a run reads its
// arrays one after another: a re-export between two reads would mix two
// problems (the old pixels with the new TOD). Its manifest, which names the
// spec that made the arrays, tells: read again after the arrays, it must be
// the one read first.
void check_unchanged(const InputSpec& in) {
  if (file_text(in.manifest) != in.manifest_text)
    throw DataError(in.dir + ": changed while it was read (manifest.yaml is not the one read at the start: a "
                             "re-export?), so the arrays read may mix two exports; nothing was solved: run again");
}

}  // namespace

InputSpec read_manifest(const std::string& dir) {
  InputSpec in;
  in.dir = dir;
  in.manifest = (fs::path(dir) / "manifest.yaml").string();
  const std::string& m = in.manifest;
  std::string why;
  in.manifest_text = read_input_file(m, 16'000'000, why);
  if (!why.empty())
    throw SpecError(m, "", why == "no such file" ? "no such file (input.dir must hold an export's manifest.yaml)" : why);
  // One document, no key twice, no alias bomb: as an experiment file (a
  // hand-edited manifest's second `tod:` would otherwise be silently ignored).
  const YAML::Node root = parse_yaml_document(in.manifest_text, m, "a manifest");
  YamlSection s(root, "", m);
  if (!root.IsMap()) throw SpecError(m, "", "expected a mapping at the top level");
  const std::string format = s.get<std::string>("format", "");
  if (format != "mapmaker-problem") s.fail("format", "expected mapmaker-problem, got \"" + format + "\"");
  const int version = s.get<int>("format_version", 0);
  if (version != kFormatVersion)
    s.fail("format_version", "this mapmaker reads version " + std::to_string(kFormatVersion) + ", got " +
                                 std::to_string(version));
  if (!s.has("nside")) s.fail("nside", "missing: the HEALPix nside of the pixel indices");
  in.nside = s.int_at_least("nside", 0, 1);
  if ((in.nside & (in.nside - 1)) != 0 || in.nside > 8192)
    s.fail("nside", "must be a power of two up to 8192, got " + std::to_string(in.nside));
  s.one_of("ordering", "", {"RING"});  // NESTED indices would need converting: refused, not guessed
  in.n_stokes = s.one_of("stokes", "", {"IQU", "I"}) == "I" ? 1 : 3;
  if (s.has("sample_rate_hz")) in.sample_rate_hz = s.positive("sample_rate_hz", 0);
  if (!s.has("lambda_t")) s.fail("lambda_t", "missing: the N⁻¹ half bandwidth (ninv_rows has lambda_t + 1 columns)");
  in.lambda_t = s.int_at_least("lambda_t", 0, 0);
  in.units = s.get<std::string>("units", in.units);
  s.get<uint64_t>("seed", 0);               // provenance only
  s.get<uint64_t>("noise_realisation", 0);  // provenance only
  s.raw("spec");                            // the experiment it came from, free-form
  s.raw("source");

  if (!s.has("arrays")) s.fail("arrays", "missing: the section naming the .npy files");
  YamlSection arrays = s.section("arrays");
  const std::vector<std::string> ints{"<i8", "<i4"}, reals{"<f8"};
  const ArrayEntry pixels = read_array_entry(arrays, "pixels", dir, ints);
  const ArrayEntry weights = read_array_entry(arrays, "weights", dir, reals);
  const ArrayEntry tod = read_array_entry(arrays, "tod", dir, reals);
  const ArrayEntry intervals = read_array_entry(arrays, "intervals", dir, ints);
  const ArrayEntry rows = read_array_entry(arrays, "ninv_rows", dir, reals);
  std::optional<ArrayEntry> sky;
  if (arrays.has("sky")) sky = read_array_entry(arrays, "sky", dir, reals);
  arrays.finish();
  s.finish();

  // The arrays against each other: every mismatch names both arrays and their lengths.
  auto mismatch = [&](const std::string& key, const std::string& what) { throw SpecError(m, "arrays." + key, what); };
  const auto& ps = pixels.header.shape;
  if (ps.size() != 1) mismatch("pixels", "expected a 1-d array (n_samples), got shape " + shape_list(ps));
  in.samples = ps[0];
  const auto& ts = tod.header.shape;
  if (ts.size() != 1 || ts[0] != in.samples)
    mismatch("tod", "tod has shape " + shape_list(ts) + ", pixels has " + std::to_string(in.samples) +
                        " samples: expected [" + std::to_string(in.samples) + "]");
  const auto& ws = weights.header.shape;
  if (ws.size() != 2 || ws[0] != in.samples || ws[1] != static_cast<std::size_t>(in.n_stokes))
    mismatch("weights", "weights has shape " + shape_list(ws) + ", expected [" + std::to_string(in.samples) + ", " +
                            std::to_string(in.n_stokes) + "] (pixels has " + std::to_string(in.samples) +
                            " samples, stokes " + (in.n_stokes == 3 ? "IQU" : "I") + ")");
  const auto& is = intervals.header.shape;
  if (is.size() != 2 || is[1] != 2)
    mismatch("intervals", "expected shape [n_intervals, 2] ([begin, end) per interval), got " + shape_list(is));
  in.intervals = is[0];
  const auto& rs = rows.header.shape;
  if (rs.size() != 2 || rs[0] != in.intervals || rs[1] != static_cast<std::size_t>(in.lambda_t) + 1)
    mismatch("ninv_rows", "ninv_rows has shape " + shape_list(rs) + ", expected [" + std::to_string(in.intervals) +
                              ", " + std::to_string(static_cast<long long>(in.lambda_t) + 1) + "] (intervals has " +
                              std::to_string(in.intervals) + " rows, lambda_t = " + std::to_string(in.lambda_t) + ")");
  if (sky) {
    const auto& ss = sky->header.shape;
    const std::size_t n_pix = 12 * static_cast<std::size_t>(in.nside) * static_cast<std::size_t>(in.nside);
    if (ss.size() != 2 || ss[0] != n_pix || ss[1] != static_cast<std::size_t>(in.n_stokes))
      mismatch("sky", "sky has shape " + shape_list(ss) + ", expected [" + std::to_string(n_pix) + ", " +
                          std::to_string(in.n_stokes) + "] (12 nside² pixels at nside " + std::to_string(in.nside) + ")");
    in.sky = sky->path;
  }
  in.pixels = pixels.path;
  in.weights = weights.path;
  in.tod = tod.path;
  in.interval_file = intervals.path;
  in.ninv_rows = rows.path;
  return in;
}

std::unique_ptr<ImportedShare> read_input_share(const InputSpec& in, int rank, int size, bool count_hits) {
  auto share = std::make_unique<ImportedShare>();
  share->total_samples = in.samples;
  share->total_intervals = in.intervals;
  const std::string source = "input " + in.dir;

  const auto bounds2 = read_npy_int(in.interval_file, read_npy_header(in.interval_file), 0, in.intervals);  // (K × 2)
  const std::vector<std::size_t> begin = interval_offsets(bounds2, in.samples, source);

  const auto parts = sim::split_intervals(begin, size);
  const std::size_t first = parts[static_cast<std::size_t>(rank)], last = parts[static_cast<std::size_t>(rank) + 1];
  const std::size_t t0 = begin[first], t1 = begin[last];
  TimeDomain& td = share->td;
  td.origin = {source, first, t0};
  td.nside = in.nside;
  td.n_stokes = in.n_stokes;
  td.lambda_t = static_cast<std::size_t>(in.lambda_t);
  for (std::size_t j = first; j <= last; ++j) td.interval_begin.push_back(begin[j] - t0);

  // P is built as the pixels and weights are read, block by block, each
  // block checked first: the share's int64 pixels (8 B a sample) and its
  // weights (24 B as stored, 16 B as Q, U pairs) are never held whole, only P
  // (5 B a sample where the weights take few pairs; docs/performance.md, "Memory").
  const NpyHeader ph = read_npy_header(in.pixels), wh = read_npy_header(in.weights);
  const int64_t n_sky = 12 * static_cast<int64_t>(in.nside) * in.nside;
  PointingBuilder builder(in.n_stokes, n_sky, WeightStorage::automatic, t1 - t0);
  if (count_hits) share->hits.assign(static_cast<std::size_t>(n_sky), 0.0);
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  for (std::size_t b = t0; b < t1; b += kBlock) {
    const std::size_t e = std::min(t1, b + kBlock);
    const auto pixels = read_npy_int(in.pixels, ph, b, e);
    validate_pixels(pixels, in.nside, td.interval_begin, td.origin, b - t0);
    if (count_hits)
      for (const int64_t p : pixels)
        if (p != kFlaggedPixel) share->hits[static_cast<std::size_t>(p)] += 1;
    const auto qu = qu_weights_from_rows(read_npy_f8(in.weights, wh, b, e), in.n_stokes, td.interval_begin,
                                         td.origin, b - t0);
    validate_samples({}, qu, td.interval_begin, td.origin, b - t0);
    builder.add(pixels, qu);
  }
  td.pointing = std::make_unique<Pointing>(builder.finish());
  // The TOD after P, once the blocks are gone: it is wanted for b alone.
  share->tod = read_npy_f8(in.tod, read_npy_header(in.tod), t0, t1);
  const auto rows = read_npy_f8(in.ninv_rows, read_npy_header(in.ninv_rows), first, last);  // (K_share × (λ + 1))
  td.ninv_rows = band_rows(rows, static_cast<std::size_t>(in.lambda_t) + 1, td.interval_begin);
  td.tod = share->tod;
  check_unchanged(in);
  return share;
}

InputSkyAtPixels read_input_sky(const InputSpec& in, std::span<const int64_t> sky_pixels, bool whole_i) {
  const std::size_t n_pix = 12 * static_cast<std::size_t>(in.nside) * static_cast<std::size_t>(in.nside);
  const auto ns = static_cast<std::size_t>(in.n_stokes);
  InputSkyAtPixels out;
  out.at_pixels.assign(sky_pixels.size() * ns, 0.0);
  if (whole_i) out.i.assign(n_pix, 0.0);
  if (in.sky.empty()) return out;
  const NpyHeader h = read_npy_header(in.sky);
  const char* stokes[] = {"I", "Q", "U"};
  constexpr std::size_t kBlock = std::size_t{1} << 16;  // rows: 1.5 MB at I Q U
  std::size_t next = 0;                                 // the first solved pixel not yet filled
  for (std::size_t b = 0; b < n_pix; b += kBlock) {
    const std::size_t e = std::min(n_pix, b + kBlock);
    const auto v = read_npy_f8(in.sky, h, b, e);  // ((e − b) × n_stokes)
    // The input sky is the reference of every map error: a NaN would make them all NaN.
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]))
        throw DataError(in.sky + ": the input sky's " + stokes[ns == 3 ? k % 3 : 0] + " is " + std::to_string(v[k]) +
                        " at HEALPix pixel " + std::to_string(b + k / ns) + " (RING, nside " +
                        std::to_string(in.nside) + ")");
    for (; next < sky_pixels.size() && static_cast<std::size_t>(sky_pixels[next]) < e; ++next)
      for (std::size_t k = 0; k < ns; ++k)
        out.at_pixels[next * ns + k] = v[(static_cast<std::size_t>(sky_pixels[next]) - b) * ns + k];
    if (whole_i)
      for (std::size_t p = b; p < e; ++p) out.i[p] = v[(p - b) * ns];
  }
  check_unchanged(in);
  return out;
}

}  // namespace mm::exp
