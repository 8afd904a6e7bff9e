// timing_report.cc: statistics, report, per-tick table and budget check of instruction counts.
#include "tools/timing/timing_report.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "firmware/app/tick_record.h"

namespace fw::timing {
namespace {

int ComponentIndex(const std::string& name) {
  for (int k = 0; k < probe::kNumComponents; ++k) {
    if (name == probe::ComponentName(static_cast<probe::Component>(k))) return k;
  }
  return -1;
}

int CounterIndex(const std::string& name) {
  for (int k = 0; k < probe::kNumCounters; ++k) {
    if (name == probe::CounterName(static_cast<probe::Counter>(k))) return k;
  }
  return -1;
}

std::vector<const RecordingCosts*> All(const std::vector<RecordingCosts>& r) {
  std::vector<const RecordingCosts*> v;
  for (const RecordingCosts& x : r) v.push_back(&x);
  return v;
}

}  // namespace

bool CoverageOf(const std::string& path, std::uint64_t from, std::uint64_t max_ticks, Coverage* c, std::string* error) {
  *c = Coverage{};
  app::TickReader reader;
  if (reader.Open(path.c_str()) != Status::kOk) {
    *error = path + ": " + reader.error();
    return false;
  }
  if ((reader.header().contents & app::kTickHasSensors) == 0) {
    *error = path + ": not a tick recording with sensor frames";
    return false;
  }
  auto rec = std::make_unique<app::TickRecord>();
  int prev = -1;
  Status s = Status::kNotFound;
  for (std::uint64_t skipped = 0; skipped < from && (s = reader.Next(rec.get())) == Status::kOk; ++skipped) {
  }
  while ((max_ticks == 0 || c->ticks < max_ticks) && (s = reader.Next(rec.get())) == Status::kOk) {
    const bool l = rec->sensors.foot_wrench[hal::kLeftFoot].force_N[2] > kContactForce_N;
    const bool r = rec->sensors.foot_wrench[hal::kRightFoot].force_N[2] > kContactForce_N;
    const int state = (l ? 1 : 0) | (r ? 2 : 0);
    ++c->ticks;
    if (l && r) {
      ++c->double_support;
    } else if (l || r) {
      ++c->single_support;
    } else {
      ++c->no_contact;
    }
    if (prev >= 0 && state != prev) ++c->contact_switches;
    prev = state;
  }
  if (s != Status::kNotFound && s != Status::kOk) {
    *error = path + ": " + reader.error();
    return false;
  }
  return true;
}

ComponentStats StatsOf(const std::vector<const RecordingCosts*>& recordings, int k) {
  ComponentStats st;
  std::vector<std::uint64_t> v;
  for (const RecordingCosts* r : recordings) {
    for (std::size_t i = 0; i < r->ticks.size(); ++i) {
      if (!r->ticks[i].marked[k]) continue;
      const std::uint64_t ir = r->ticks[i].ir[k];
      if (v.empty() || ir > st.max) {
        st.max = ir;
        st.max_tick = r->tick_index[i];
      }
      v.push_back(ir);
    }
  }
  st.ticks = v.size();
  if (!v.empty()) {
    std::sort(v.begin(), v.end());
    st.median = v[(v.size() - 1) / 2];
  }
  return st;
}

CounterStats CounterStatsOf(const std::vector<const RecordingCosts*>& recordings, int k) {
  CounterStats st;
  for (const RecordingCosts* r : recordings) {
    for (std::size_t i = 0; i < r->ticks.size(); ++i) {
      const TickCost& t = r->ticks[i];
      if (!t.counted[k]) continue;
      if (!st.counted || t.counter_max[k] > st.max) {
        st.max = t.counter_max[k];
        st.max_tick = r->tick_index[i];
      }
      st.counted = true;
    }
  }
  return st;
}

bool ParseBudget(const std::string& text, std::vector<BudgetEntry>* budget, std::string* error) {
  budget->clear();
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string name, value, extra;
    if (!(fields >> name)) continue;
    char* end = nullptr;
    if (!(fields >> value) || (fields >> extra)) {
      *error = "line " + std::to_string(n) + ": expected 'name max'";
      return false;
    }
    const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
    if (end == value.c_str() || *end != '\0') {
      *error = "line " + std::to_string(n) + ": '" + value + "' is not a count";
      return false;
    }
    if (ComponentIndex(name) < 0 && CounterIndex(name) < 0) {
      *error = "line " + std::to_string(n) + ": unknown component or counter '" + name + "'";
      return false;
    }
    budget->push_back(BudgetEntry{name, v, n});
  }
  return true;
}

void WriteReport(std::FILE* out, const std::string& title, const std::vector<RecordingCosts>& recordings) {
  std::fprintf(out, "%s\n\n", title.c_str());
  std::fprintf(out, "%-10s %7s %7s %7s %7s %9s %7s  %s\n", "recording", "ticks", "double", "single", "none", "switches",
               "non_ok", "source");
  for (const RecordingCosts& r : recordings) {
    const Coverage& c = r.coverage;
    std::fprintf(out, "%-10s %7llu %7llu %7llu %7llu %9llu %7llu  %s\n", r.name.c_str(),
                 static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(c.double_support),
                 static_cast<unsigned long long>(c.single_support), static_cast<unsigned long long>(c.no_contact),
                 static_cast<unsigned long long>(c.contact_switches), static_cast<unsigned long long>(r.non_ok),
                 r.source.c_str());
  }
  std::fprintf(out, "\ninstructions per tick (median / max; max_tick = recording tick of the maximum)\n");
  std::fprintf(out, "%-14s %-10s %7s %12s %12s %9s\n", "component", "recording", "ticks", "median", "max", "max_tick");
  const std::vector<const RecordingCosts*> all = All(recordings);
  for (int k = 0; k < probe::kNumComponents; ++k) {
    const char* name = probe::ComponentName(static_cast<probe::Component>(k));
    const ComponentStats total = StatsOf(all, k);
    if (total.ticks == 0) {
      std::fprintf(out, "%-14s %-10s %7s %12s %12s %9s\n", name, "all", "-", "not marked", "-", "-");
      continue;
    }
    for (const RecordingCosts& r : recordings) {
      const ComponentStats s = StatsOf({&r}, k);
      if (s.ticks == 0) continue;
      std::fprintf(out, "%-14s %-10s %7llu %12llu %12llu %9llu\n", name, r.name.c_str(),
                   static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.median),
                   static_cast<unsigned long long>(s.max), static_cast<unsigned long long>(s.max_tick));
    }
    std::fprintf(out, "%-14s %-10s %7llu %12llu %12llu %9llu\n", name, "all", static_cast<unsigned long long>(total.ticks),
                 static_cast<unsigned long long>(total.median), static_cast<unsigned long long>(total.max),
                 static_cast<unsigned long long>(total.max_tick));
  }
  std::fprintf(out, "\nworst iteration counts per tick\n");
  for (int k = 0; k < probe::kNumCounters; ++k) {
    const CounterStats s = CounterStatsOf(all, k);
    const char* name = probe::CounterName(static_cast<probe::Counter>(k));
    if (!s.counted) {
      std::fprintf(out, "%-22s not counted (no such method in this run)\n", name);
    } else {
      std::fprintf(out, "%-22s max %d (tick %llu)\n", name, s.max, static_cast<unsigned long long>(s.max_tick));
    }
  }
}

void WritePerTick(std::FILE* out, const std::vector<RecordingCosts>& recordings) {
  std::fprintf(out, "recording tick component instructions\n");
  for (const RecordingCosts& r : recordings) {
    for (std::size_t i = 0; i < r.ticks.size(); ++i) {
      for (int k = 0; k < probe::kNumComponents; ++k) {
        if (!r.ticks[i].marked[k]) continue;
        std::fprintf(out, "%s %llu %s %llu\n", r.name.c_str(), static_cast<unsigned long long>(r.tick_index[i]),
                     probe::ComponentName(static_cast<probe::Component>(k)),
                     static_cast<unsigned long long>(r.ticks[i].ir[k]));
      }
      for (int k = 0; k < probe::kNumCounters; ++k) {
        if (!r.ticks[i].counted[k]) continue;
        std::fprintf(out, "%s %llu %s %d\n", r.name.c_str(), static_cast<unsigned long long>(r.tick_index[i]),
                     probe::CounterName(static_cast<probe::Counter>(k)), r.ticks[i].counter_max[k]);
      }
    }
  }
}

int CheckBudget(std::FILE* out, const std::vector<BudgetEntry>& budget, const std::vector<RecordingCosts>& recordings,
                const std::string& budget_path) {
  const std::vector<const RecordingCosts*> all = All(recordings);
  int failures = 0;
  for (const BudgetEntry& b : budget) {
    const int k = ComponentIndex(b.name);
    const int c = CounterIndex(b.name);
    bool measured = false;
    std::uint64_t worst = 0;
    std::uint64_t at = 0;
    if (k >= 0) {
      const ComponentStats s = StatsOf(all, k);
      measured = s.ticks > 0;
      worst = s.max;
      at = s.max_tick;
    } else if (c >= 0) {
      const CounterStats s = CounterStatsOf(all, c);
      measured = s.counted;
      worst = static_cast<std::uint64_t>(std::max(0, s.max));
      at = s.max_tick;
    } else {
      std::fprintf(out, "budget: FAIL %s: unknown name (%s:%d)\n", b.name.c_str(), budget_path.c_str(), b.line);
      ++failures;
      continue;
    }
    if (!measured) {
      std::fprintf(out, "budget: not measured %s (budget %llu, %s:%d)\n", b.name.c_str(),
                   static_cast<unsigned long long>(b.max), budget_path.c_str(), b.line);
    } else if (worst > b.max) {
      std::fprintf(out, "budget: FAIL %s: max %llu at tick %llu exceeds the budget %llu (%s:%d)\n", b.name.c_str(),
                   static_cast<unsigned long long>(worst), static_cast<unsigned long long>(at),
                   static_cast<unsigned long long>(b.max), budget_path.c_str(), b.line);
      ++failures;
    } else {
      std::fprintf(out, "budget: ok %s: max %llu <= %llu (%.0f %% of the budget)\n", b.name.c_str(),
                   static_cast<unsigned long long>(worst), static_cast<unsigned long long>(b.max),
                   b.max > 0 ? 100.0 * static_cast<double>(worst) / static_cast<double>(b.max) : 0.0);
    }
  }
  return failures;
}

}  // namespace fw::timing
