// ZooSegmentIntegralBench: the cost of one zoo::LinearSegmentWeights call (Rendering/
// zooSegmentIntegral.h), in double and in float, on classes of inputs that take its different
// branches (the thin series by tier, the two-piece band, the closed forms).
//
//   build/bin/ZooSegmentIntegralBench [--inputs N] [--repeats R]
//
// For each class, N precomputed (a, c) pairs (default 200,000; fixed seed) are run through the
// function in a loop R times (default 7); the best loop gives the time per call. The results are
// summed into a value that is printed so that the loop cannot be optimised away. Prints a
// Markdown table. A benchmark, not a test: compare within one run.
#include "zooSegmentIntegral.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace
{
struct InputClass
{
  const char* Name;
  // Draws one (a, c) pair.
  std::pair<double, double> (*Draw)(std::mt19937_64& rng);
};

double Uniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

double LogUniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::exp(Uniform(rng, std::log(lo), std::log(hi)));
}

// a + c log-uniform in [lo, hi], the share of a uniform.
std::pair<double, double> Split(std::mt19937_64& rng, double lo, double hi)
{
  const double s = LogUniform(rng, lo, hi);
  const double share = Uniform(rng, 0.0, 1.0);
  return { s * share, s * (1.0 - share) };
}

const InputClass kClasses[] = {
  { "a + c in 1e-4 .. 1e-2 (low-order series)",
    [](std::mt19937_64& r) { return Split(r, 1e-4, 1e-2); } },
  { "a + c in 0.1 .. 1 (series, orders 10 to 14)",
    [](std::mt19937_64& r) { return Split(r, 0.1, 1.0); } },
  { "a + c in 1 .. 2 (series, orders 15 to 18)",
    [](std::mt19937_64& r) { return Split(r, 1.0, 2.0); } },
  { "a + c in 2 .. 4 (two pieces of the series)",
    [](std::mt19937_64& r) { return Split(r, 2.0, 4.0); } },
  { "a + c in 4 .. 1e4 (closed forms)",
    [](std::mt19937_64& r) { return Split(r, 4.0, 1e4); } },
  { "a + c in 4 .. 1e4, c = a(1 +- 1e-6)",
    [](std::mt19937_64& r) {
      const double a = LogUniform(r, 2.0, 5e3);
      return std::make_pair(a, a * (1.0 + Uniform(r, -1e-6, 1e-6)));
    } },
  { "a and c each log-uniform in 1e-8 .. 1e4",
    [](std::mt19937_64& r) {
      return std::make_pair(LogUniform(r, 1e-8, 1e4), LogUniform(r, 1e-8, 1e4));
    } },
};

// Nanoseconds per call, best of `repeats` loops over the inputs.
template <typename Real>
double NanosecondsPerCall(const std::vector<std::pair<double, double>>& inputs, int repeats,
  double& checksum)
{
  std::vector<std::pair<Real, Real>> in(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i)
  {
    in[i] = { static_cast<Real>(inputs[i].first), static_cast<Real>(inputs[i].second) };
  }
  double best = 1e300;
  for (int r = 0; r < repeats; ++r)
  {
    Real sum = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const auto& ac : in)
    {
      const zoo::SegmentWeights<Real> w = zoo::LinearSegmentWeights<Real>(ac.first, ac.second);
      sum += w.Front + w.Back + w.Opacity;
    }
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds);
    checksum += static_cast<double>(sum);
  }
  return 1e9 * best / static_cast<double>(in.size());
}

[[noreturn]] void Usage(const char* why)
{
  std::fprintf(stderr,
    "ZooSegmentIntegralBench: error: %s\nusage: ZooSegmentIntegralBench [--inputs N] "
    "[--repeats R]\n",
    why);
  std::exit(1);
}
}

int main(int argc, char* argv[])
{
  long inputs = 200000;
  int repeats = 7;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if ((arg == "--inputs" || arg == "--repeats") && i + 1 == argc)
    {
      Usage((arg + " needs a value").c_str());
    }
    if (arg == "--inputs" || arg == "--repeats")
    {
      char* end = nullptr;
      const long value = std::strtol(argv[++i], &end, 10);
      const long most = arg == "--inputs" ? 100000000L : 1000L;
      if (!end || *end != '\0' || value < 1 || value > most)
      {
        Usage((arg + " wants an integer from 1 to " + std::to_string(most)).c_str());
      }
      if (arg == "--inputs")
      {
        inputs = value;
      }
      else
      {
        repeats = static_cast<int>(value);
      }
    }
    else
    {
      Usage(("unknown argument " + arg).c_str());
    }
  }
  std::printf("| inputs | double | float |\n|---|---|---|\n");
  double checksum = 0.0;
  std::mt19937_64 rng(20261215);
  for (const InputClass& cls : kClasses)
  {
    std::vector<std::pair<double, double>> pairs(static_cast<std::size_t>(inputs));
    for (auto& p : pairs)
    {
      p = cls.Draw(rng);
    }
    const double nsDouble = NanosecondsPerCall<double>(pairs, repeats, checksum);
    const double nsFloat = NanosecondsPerCall<float>(pairs, repeats, checksum);
    std::printf("| %s | %.0f ns | %.0f ns |\n", cls.Name, nsDouble, nsFloat);
  }
  std::printf("\n(checksum %.6g)\n", checksum);
  return 0;
}
