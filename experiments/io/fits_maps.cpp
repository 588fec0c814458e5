#include "experiments/io/fits_maps.hpp"

#include <healpix_cxx/error_handling.h>
#include <healpix_cxx/fitshandle.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "experiments/io/captured_stderr.hpp"
#include "experiments/io/fault_injection.hpp"
#include "experiments/io/output_files.hpp"

namespace mm::exp {

namespace {

// Pixels per chunk of a streamed file: (columns + 1) × 16384 doubles, 1.9 MB
// for the 14 columns of a map with its products.
constexpr std::size_t kChunkPixels = 16384;

std::vector<std::string> column_names(const FitsHeader& h) {
  if (!h.names.empty()) return h.names;
  if (h.columns == 1) return {"TEMPERATURE"};
  if (h.columns == 3) return {"TEMPERATURE", "Q_POLARISATION", "U_POLARISATION"};
  throw std::invalid_argument("HealpixFitsWriter: 1 or 3 maps, or a name and unit for each, got " +
                              std::to_string(h.columns) + " maps");
}

// Pixels [first, first + n) of the sources' columns (c in all), summed over
// the processes with weights 1 / holders: sum ((c + 1) × n, column after
// column, then the coverage), NaN in the columns where no process holds the
// pixel. next: the first local pixel not yet added (PixelDomain's pixels are
// ascending), moved past the chunk. Collective.
void reduce_chunk(const PixelDomain& domain, std::span<const PixelColumns> sources, std::size_t c, std::size_t first,
                  std::size_t n, std::size_t& next, std::vector<double>& sum) {
  const auto pix = domain.sky_pixels();
  sum.assign((c + 1) * n, 0.0);
  for (; next < pix.size() && static_cast<std::size_t>(pix[next]) < first + n; ++next) {
    const std::size_t s = static_cast<std::size_t>(pix[next]) - first;
    const double weight = domain.weight(next);
    std::size_t col = 0;
    for (const PixelColumns& src : sources) {
      for (std::size_t k = 0; k < src.width; ++k) sum[(col + k) * n + s] += weight * src.values[next * src.width + k];
      col += src.width;
    }
    sum[c * n + s] += weight;
  }
  domain.comm().allreduce_sum(sum);
  for (std::size_t s = 0; s < n; ++s)
    if (!(sum[c * n + s] > 0))
      for (std::size_t k = 0; k < c; ++k) sum[k * n + s] = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

struct HealpixFitsWriter::State {
  std::string path, tmp;
  fitshandle* out = nullptr;
  std::size_t columns = 0, npix = 0, next = 0;
  std::vector<double> buffer;  // one column of a chunk, NaN as UNSEEN

  // HEALPix reports CFITSIO's errors (a full disk, a folder without write
  // permission) as PlanckError, which is no std::exception. A failed close
  // has already freed CFITSIO's handle while fitshandle still holds it, and
  // its destructor would close it again (a double free: SIGABRT): such a
  // handle is abandoned, reachable, never destroyed.
  [[noreturn]] void fail(const PlanckError& e, int err, bool closing) {
    static std::vector<fitshandle*> abandoned;
    bool closed = false;  // a write failed before the close: close it once (its descriptor)
    if (!closing) {
      const CapturedStderr held;  // the close's own error stack
      try {
        out->close();
        closed = true;
      } catch (const PlanckError&) {
      }
    }
    if (closed) delete out;
    else abandoned.push_back(out);
    out = nullptr;
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // no partial map left behind
    throw OutputError(path + ": cannot write the FITS map: " + (err != 0 ? std::string(std::strerror(err)) + " (" : "") +
                      "HEALPix: " + e.what() + (err != 0 ? ")" : ""));
  }

  // Runs f, a HEALPix call, with its stderr held back: on a PlanckError the
  // held text (CFITSIO's error stack) goes to the debug log and fail() throws
  // the one-line OutputError; on success anything it printed is passed on.
  template <class F>
  void guarded(F&& f, bool closing) {
    std::optional<PlanckError> error;
    std::string said;
    int err = 0;
    {
      const CapturedStderr held;
      errno = 0;
      try {
        f();
      } catch (const PlanckError& e) {
        err = errno;
        error = e;
      }
      said = held.text();
    }
    if (error) {
      if (!said.empty()) spdlog::debug("{}: HEALPix and CFITSIO said:\n{}", path, said);
      fail(*error, err, closing);
    }
    if (!said.empty()) std::fputs(said.c_str(), stderr);
  }
};

HealpixFitsWriter::HealpixFitsWriter(const std::string& path, const FitsHeader& header) : s_(std::make_unique<State>()) {
  const std::vector<std::string> names = column_names(header);
  if (!header.column_units.empty() && header.column_units.size() != names.size())
    throw std::invalid_argument("HealpixFitsWriter: " + std::to_string(names.size()) + " columns, " +
                                std::to_string(header.column_units.size()) + " units");
  s_->path = path;
  s_->tmp = temporary_path(path);
  s_->columns = names.size();
  s_->npix = static_cast<std::size_t>(12) * static_cast<std::size_t>(header.nside) * static_cast<std::size_t>(header.nside);
  // Written beside path and renamed over it: a reader, or a kill, sees the
  // previous map or the new one, never a part of it.
  std::error_code ignored;
  std::filesystem::remove(s_->tmp, ignored);  // CFITSIO does not overwrite
  if (const int injected = fault_point("write", s_->tmp); injected != 0) fail_output("write the FITS map", path, injected);
  s_->out = new fitshandle;
  s_->guarded([&] {
    s_->out->create(s_->tmp);
    arr<std::string> cols(names.size());
    for (std::size_t k = 0; k < names.size(); ++k) cols[k] = names[k];
    prepare_Healpix_fitsmap(*s_->out, Healpix_Base(header.nside, RING, SET_NSIDE), PLANCK_FLOAT64, cols);
    // HEALPix's own I, Q, U file names its polarisation convention.
    if (header.names.empty() && names.size() == 3) s_->out->set_key("POLCCONV", std::string("COSMO"));
    s_->out->set_key("COORDSYS", header.coordinates, "pixelisation coordinate system");
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string& unit = header.column_units.empty() ? header.units : header.column_units[k];
      if (!unit.empty()) s_->out->set_key("TUNIT" + std::to_string(k + 1), unit, "physical unit");
    }
  }, false);
}

HealpixFitsWriter::~HealpixFitsWriter() {
  if (!s_ || !s_->out) return;
  const CapturedStderr held;  // an abandoned map: its close's errors are not the user's news
  try {
    s_->out->close();
    delete s_->out;
  } catch (const PlanckError&) {  // abandoned, as in fail()
  }
  std::error_code ignored;
  std::filesystem::remove(s_->tmp, ignored);
}

std::size_t HealpixFitsWriter::columns() const { return s_->columns; }

void HealpixFitsWriter::write(std::size_t first, std::size_t count, std::span<const double> values) {
  if (!s_->out) throw std::logic_error("HealpixFitsWriter::write after a failure or commit");
  if (first != s_->next || first + count > s_->npix || values.size() != s_->columns * count)
    throw std::invalid_argument("HealpixFitsWriter::write: pixels [" + std::to_string(first) + ", +" +
                                std::to_string(count) + ") with " + std::to_string(values.size()) +
                                " values, expected pixel " + std::to_string(s_->next) + " on and " +
                                std::to_string(s_->columns) + " values a pixel");
  s_->buffer.resize(count);
  s_->guarded([&] {
    for (std::size_t k = 0; k < s_->columns; ++k) {
      for (std::size_t i = 0; i < count; ++i) {
        const double v = values[k * count + i];
        s_->buffer[i] = std::isfinite(v) ? v : Healpix_undef;
      }
      s_->out->write_column_raw(static_cast<int>(k) + 1, s_->buffer.data(), static_cast<int64>(count),
                                static_cast<int64>(first));
    }
  }, false);
  s_->next += count;
}

void HealpixFitsWriter::commit() {
  if (!s_->out) throw std::logic_error("HealpixFitsWriter::commit after a failure or commit");
  if (s_->next != s_->npix)
    throw std::logic_error("HealpixFitsWriter::commit after " + std::to_string(s_->next) + " of " +
                           std::to_string(s_->npix) + " pixels");
  s_->guarded([&] { s_->out->close(); }, true);  // flushes: a full disk shows here, as an exception, not in a destructor
  delete s_->out;
  s_->out = nullptr;
  const std::string& path = s_->path;
  if (const int injected = fault_point("rename", path); injected != 0 || ::rename(s_->tmp.c_str(), path.c_str()) != 0) {
    const int err = injected != 0 ? injected : errno;
    std::error_code ignored;
    std::filesystem::remove(s_->tmp, ignored);
    fail_output("replace the FITS map", path, err);
  }
}

void write_healpix_fits(const std::string& path, const FitsColumns& columns) {
  if (!columns.names.empty() && (columns.names.size() != columns.maps.size() ||
                                 columns.column_units.size() != columns.maps.size()))
    throw std::invalid_argument("write_healpix_fits: a name and unit for each of the " +
                                std::to_string(columns.maps.size()) + " maps");
  if (columns.maps.empty()) throw std::invalid_argument("write_healpix_fits: no map");
  const std::size_t npix = columns.maps[0]->size();
  const auto nside = static_cast<int>(std::lround(std::sqrt(static_cast<double>(npix) / 12.0)));
  HealpixFitsWriter w(path, {.nside = nside, .names = columns.names, .column_units = columns.column_units,
                             .units = columns.units, .coordinates = columns.coordinates, .columns = columns.maps.size()});
  std::vector<double> chunk;
  for (std::size_t first = 0; first < npix; first += kChunkPixels) {
    const std::size_t n = std::min(kChunkPixels, npix - first);
    chunk.clear();
    for (const auto* m : columns.maps) chunk.insert(chunk.end(), m->begin() + static_cast<long>(first),
                                                    m->begin() + static_cast<long>(first + n));
    w.write(first, n, chunk);
  }
  w.commit();
}

void write_solved_pixels_fits(const std::string& path, const FitsHeader& header, const PixelDomain& domain,
                              std::span<const PixelColumns> sources, bool writer, std::vector<double>* first_column) {
  std::size_t c = 0;
  for (const PixelColumns& src : sources) c += src.width;
  const std::size_t npix =
      static_cast<std::size_t>(12) * static_cast<std::size_t>(header.nside) * static_cast<std::size_t>(header.nside);
  // A failure on the writer (a full disk) is kept until the last chunk's
  // reduction, which the other processes are in too, and thrown then.
  std::exception_ptr failed;
  std::unique_ptr<HealpixFitsWriter> w;
  if (writer) try {
      w = std::make_unique<HealpixFitsWriter>(path, header);
      if (w->columns() != c)
        throw std::invalid_argument("write_solved_pixels_fits: " + std::to_string(c) + " columns of values for " +
                                    std::to_string(w->columns()) + " in the header");
    } catch (...) {
      failed = std::current_exception();
      w.reset();
    }
  if (first_column) first_column->assign(npix, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> sum;  // ((c + 1) × n): each column's sums, then the coverage
  std::size_t next = 0;     // the first local pixel not yet added
  for (std::size_t first = 0; first < npix; first += kChunkPixels) {
    const std::size_t n = std::min(kChunkPixels, npix - first);
    reduce_chunk(domain, sources, c, first, n, next, sum);
    if (first_column) std::copy_n(sum.begin(), n, first_column->begin() + static_cast<long>(first));
    if (w) try {
        w->write(first, n, std::span<const double>(sum.data(), c * n));
      } catch (...) {
        failed = std::current_exception();
        w.reset();
      }
  }
  if (w) try {
      w->commit();
    } catch (...) {
      failed = std::current_exception();
    }
  if (failed) std::rethrow_exception(failed);
}

std::vector<std::vector<double>> full_sky_columns(const PixelDomain& domain, std::span<const double> x,
                                                  std::size_t ns, int nside) {
  const auto npix = static_cast<std::size_t>(12) * static_cast<std::size_t>(nside) * static_cast<std::size_t>(nside);
  const PixelColumns source{x, ns};
  std::vector<double> sum;
  std::size_t next = 0;
  reduce_chunk(domain, std::span<const PixelColumns>(&source, 1), ns, 0, npix, next, sum);  // the sky as one chunk
  std::vector<std::vector<double>> maps(ns);
  for (std::size_t k = 0; k < ns; ++k) maps[k].assign(sum.begin() + static_cast<long>(k * npix),
                                                      sum.begin() + static_cast<long>((k + 1) * npix));
  return maps;
}

}  // namespace mm::exp
