#include "sweep.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "blockflow/error.h"
#include "blockflow/simulator.h"
#include "blockflow/text.h"

namespace blockflow::runner {
namespace {

double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < text.size() && text[used] == ' ') ++used;
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw SweepError("blockflow: error: --vary " + what + ": '" + text + "' is not a number");
  }
  return value;
}

// splitmix64: a fixed generator, so that --seed S gives the same points everywhere.
std::uint64_t next_random(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform(std::uint64_t& state) {  // in [0, 1)
  return static_cast<double>(next_random(state) >> 11) * 0x1.0p-53;
}

// A CSV field: quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

constexpr std::size_t kMaxPoints = 10'000'000;

}  // namespace

Variation parse_variation(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw SweepError(
        "blockflow: error: --vary expects NAME=a:step:b, NAME=a:b or NAME=v1,v2,...; got '" + text +
        "'");
  }
  Variation v;
  v.name = text.substr(0, eq);
  const std::string spec = text.substr(eq + 1);
  const std::string what = v.name;
  if (spec.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::size_t begin = 0;
    for (std::size_t colon; (colon = spec.find(':', begin)) != std::string::npos;
         begin = colon + 1) {
      parts.push_back(spec.substr(begin, colon - begin));
    }
    parts.push_back(spec.substr(begin));
    if (parts.size() == 2) {
      v.is_range = true;
      v.low = number(parts[0], what);
      v.high = number(parts[1], what);
      if (!(v.low <= v.high)) {
        throw SweepError("blockflow: error: --vary " + what + ": the range " + spec +
                         " is empty (a > b)");
      }
      return v;
    }
    if (parts.size() != 3) {
      throw SweepError("blockflow: error: --vary " + what +
                       ": a range is a:step:b (or a:b for --samples), not '" + spec + "'");
    }
    const double a = number(parts[0], what), step = number(parts[1], what),
                 b = number(parts[2], what);
    if (!(step > 0) || !(a <= b)) {
      throw SweepError("blockflow: error: --vary " + what + ": " + spec +
                       " needs a positive step and a <= b");
    }
    v.is_range = true;
    v.low = a;
    v.high = b;
    // k steps from a, up to b and a hair over it (so that 0:0.1:1 ends at 1).
    const double count = std::floor((b - a) / step * (1 + 1e-12) + 1e-9) + 1;
    if (count > static_cast<double>(kMaxPoints)) {
      throw SweepError("blockflow: error: --vary " + what + ": " + spec + " has more than " +
                       std::to_string(kMaxPoints) + " values");
    }
    for (long k = 0; k < static_cast<long>(count); ++k) {
      v.values.push_back(number_text(a + static_cast<double>(k) * step));
    }
    return v;
  }
  for (std::string& value : split_trimmed(spec, ',')) {
    if (value.empty()) {
      throw SweepError("blockflow: error: --vary " + what + ": an empty value in '" + spec + "'");
    }
    v.values.push_back(std::move(value));
  }
  return v;
}

std::vector<std::vector<std::string>> sweep_points(const std::vector<Variation>& variations,
                                                   Combination combination, long count,
                                                   std::uint64_t seed) {
  std::vector<std::vector<std::string>> points;
  if (variations.empty()) throw SweepError("blockflow: error: a sweep needs at least one --vary");
  if (combination == Combination::kSamples) {
    if (count <= 0 || static_cast<std::size_t>(count) > kMaxPoints) {
      throw SweepError("blockflow: error: --samples must be 1 to " + std::to_string(kMaxPoints));
    }
    std::uint64_t state = seed;
    for (long i = 0; i < count; ++i) {
      std::vector<std::string> point;
      for (const Variation& v : variations) {
        if (v.is_range) {
          point.push_back(number_text(v.low + (v.high - v.low) * uniform(state)));
        } else {
          point.push_back(v.values[next_random(state) % v.values.size()]);
        }
      }
      points.push_back(std::move(point));
    }
    return points;
  }
  for (const Variation& v : variations) {
    if (v.values.empty()) {
      throw SweepError(
          "blockflow: error: --vary " + v.name +
          ": a range a:b draws random values (--samples N); for a grid write a:step:b");
    }
  }
  if (combination == Combination::kZip) {
    const std::size_t n = variations[0].values.size();
    for (const Variation& v : variations) {
      if (v.values.size() != n) {
        throw SweepError("blockflow: error: --zip pairs the i-th values: --vary " +
                         variations[0].name + " has " + std::to_string(n) + ", " + v.name +
                         " has " + std::to_string(v.values.size()));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::string> point;
      for (const Variation& v : variations) point.push_back(v.values[i]);
      points.push_back(std::move(point));
    }
    return points;
  }
  double total = 1;
  for (const Variation& v : variations) total *= static_cast<double>(v.values.size());
  if (total > static_cast<double>(kMaxPoints)) {
    throw SweepError("blockflow: error: the grid has " + number_text(total) +
                     " points, more than " + std::to_string(kMaxPoints));
  }
  std::vector<std::size_t> index(variations.size(), 0);
  for (;;) {
    std::vector<std::string> point;
    for (std::size_t j = 0; j < variations.size(); ++j)
      point.push_back(variations[j].values[index[j]]);
    points.push_back(std::move(point));
    std::size_t j = variations.size();
    while (j > 0 && ++index[j - 1] == variations[j - 1].values.size()) index[--j] = 0;
    if (j == 0) break;  // the first variation wrapped: every combination made
  }
  return points;
}

CompileOptions point_options(const SweepJob& job, std::size_t i) {
  CompileOptions options = job.options;
  for (std::size_t j = 0; j < job.names.size(); ++j) {
    options.parameter_overrides.push_back({job.names[j], job.points[i][j], "--vary"});
  }
  return options;
}

RunResult run_point(const SweepJob& job, std::size_t i) {
  RunResult result;
  result.metrics.assign(job.metric_names.size(), std::numeric_limits<double>::quiet_NaN());
  const CompileOptions options = point_options(job, i);
  try {
    const CompiledModel model = compile(*job.diagram, *job.registry, options);
    Simulation simulation(model);
    const RunSummary summary = simulation.run(nullptr);
    for (std::size_t m = 0; m < summary.metrics.size() && m < result.metrics.size(); ++m) {
      result.metrics[m] = summary.metrics[m].value;
    }
  } catch (const DiagramError& e) {  // a value the diagram refuses, say a negative J
    result.status = e.what();
  } catch (const SimulationError& e) {
    result.status = e.what();
  } catch (const std::exception& e) {
    result.status = std::string("blockflow: internal error: ") + e.what();
  }
  return result;
}

std::vector<RunResult> run_points(const SweepJob& job, int threads,
                                  const std::function<void(std::size_t)>& done) {
  std::vector<RunResult> results(job.points.size());
  std::atomic<std::size_t> next{0};
  std::mutex report;
  std::size_t finished = 0;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < job.points.size();) {
      results[i] = run_point(job, i);
      const std::lock_guard lock(report);
      if (done) done(++finished);
    }
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(job.points.size())));
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();  // this thread is one of them
  for (std::thread& t : pool) t.join();
  return results;
}

std::string sweep_csv(const SweepJob& job, const std::vector<RunResult>& results) {
  // Appended piece by piece (g++ 12 warns, wrongly, on "," + text).
  std::string csv = "run";
  auto field = [&csv](const std::string& text) {
    csv += ',';
    csv += csv_field(text);
  };
  for (const std::string& name : job.names) field(name);
  for (const std::string& name : job.metric_names) field(name);
  csv += ",status\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    csv += std::to_string(i + 1);
    for (const std::string& value : job.points[i]) field(value);
    for (double m : results[i].metrics) field(std::isnan(m) ? "" : number_text(m));
    field(results[i].status);
    csv += '\n';
  }
  return csv;
}

}  // namespace blockflow::runner
