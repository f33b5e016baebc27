/* bondgran: data files, checked.

   bondgran/read_data FILE [read_data keywords ...]
     read_data FILE ... with the reference positions routed to their store (fix bgref NULL "Bond
     Reference Positions"), which it creates if missing (bondgran_reference.h), and with
     special_bonds lj/coul 0 1 1 where the weights are LAMMPS's defaults, after checking the file: LAMMPS's own readers trust the row counts of
     the header, so a truncated file is misread ("Incorrect atom format"), and fix
     property/atom's reader hangs on a non-finite value on more than one rank and crashes on a
     short section. Rank 0 reads the file once: every section must hold as many complete rows as
     the header announces, and every reference row must be "ID x y z" with a new positive ID and
     finite numbers. The first problem stops the command with its line.

   bondgran/write_data FILE [write_data keywords ...]
     write_data into FILE.part, which is checked as above and renamed to FILE only when complete:
     a full disk makes LAMMPS's writer throw or stop short, and a kill leaves a partial file;
     neither may leave a file under the name a later stage reads.

   See doc/bondgran_read_data.md and doc/bondgran_write_data.md. */

#include "bondgran_data_file.h"

#include "bondgran_reference.h"
#include "bondgran_util.h"

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "read_data.h"
#include "write_data.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_set>
#include <vector>

using namespace LAMMPS_NS;

void BondgranReadData::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "bondgran/read_data needs: FILE [read_data keywords ...]");
  const std::string problem = comm->me == 0 ? bondgran_check_data_file(arg[0]) : std::string();
  BondgranUtil::error_all_if(lmp, !problem.empty(), "bondgran/read_data: " + problem, FLERR);

  // before read_data builds the special lists, and the store its section goes to
  BondgranUtil::ensure_special_bonds(lmp, "bondgran/read_data");
  BondgranReference::require(lmp, "bondgran/read_data");
  std::vector<char *> args(arg, arg + narg);
  std::string fix_id = BondgranReference::FIX_ID, none = "NULL",
              section = BondgranReference::SECTION, keyword = "fix";
  for (std::string *s : {&keyword, &fix_id, &none, &section}) args.push_back(&(*s)[0]);
  ReadData(lmp).command((int) args.size(), args.data());
  BondgranReference::require(lmp, "bondgran/read_data");    // the box exists: now its writer
}

namespace {

// a row of numbers: the text before any comment starts with a digit, sign or point
bool is_row(const std::string &text)
{
  return !text.empty() && (isdigit((unsigned char) text[0]) || strchr("+-.", text[0]));
}

std::string strip(const char *line)
{
  std::string s(line, strcspn(line, "#"));
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// "ID x y z" with a positive integer ID and three finite numbers, else why not
std::string reference_row(const std::string &text, long long &id)
{
  char *end;
  const char *p = text.c_str();
  id = strtoll(p, &end, 10);
  if (end == p || (*end && !isspace((unsigned char) *end)) || id <= 0)
    return "the first value must be a positive atom ID";
  for (int d = 0; d < 3; d++) {
    p = end;
    const double v = strtod(p, &end);
    if (end == p) return "expected 'ID x y z' (4 numbers)";
    if (!std::isfinite(v)) return "the reference position is not finite";
  }
  while (*end && isspace((unsigned char) *end)) end++;
  if (*end) return "expected 'ID x y z' (4 numbers), got more";
  return "";
}

}    // namespace

std::string LAMMPS_NS::bondgran_check_data_file(const std::string &file)
{
  const bool gz = file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0;
  FILE *fp = gz ? popen(("gzip -dc '" + file + "'").c_str(), "r") : fopen(file.c_str(), "r");
  if (!fp) return fmt::format("cannot open {}: {}", file, utils::getsyserror());

  // rows each section must hold, from the header counts
  std::map<std::string, long long> expected;
  long long natoms = -1;
  std::string current, problem;
  long long rows = 0, number = 0;
  bool in_header = true;
  std::unordered_set<long long> ids;
  std::vector<char> line(1 << 16);

  auto close_section = [&]() {
    if (current.empty() || !problem.empty()) return;
    auto it = expected.find(current);
    if (it != expected.end() && rows != it->second)
      problem = fmt::format("{}: section {} has {} rows, the header announces {}: the file is "
                            "truncated or malformed (write it again)", file, current, rows,
                            it->second);
  };

  while (problem.empty() && fgets(line.data(), (int) line.size(), fp)) {
    number++;
    if (!strchr(line.data(), '\n') && !feof(fp)) {
      problem = fmt::format("{}:{}: line longer than {} characters", file, number, line.size());
      break;
    }
    if (number == 1) continue;    // title
    const std::string text = strip(line.data());
    if (text.empty()) continue;
    if (!strchr(line.data(), '\n')) {
      problem = fmt::format("{}:{}: the file ends in the middle of a line: it is truncated "
                            "(write it again)", file, number);
      break;
    }
    if (in_header && is_row(text)) {
      long long n;
      char word[64];
      if (sscanf(text.c_str(), "%lld %63s", &n, word) == 2 && strchr(text.c_str(), ' ')) {
        const std::string rest = text.substr(text.find_first_of(" \t") + 1);
        if (rest == "atoms") {
          natoms = n;
          expected["Atoms"] = expected["Velocities"] = expected[BondgranReference::SECTION] = n;
        } else if (rest == "bonds") {
          expected["Bonds"] = n;
        }
      }
      continue;
    }
    if (!is_row(text)) {    // a section keyword
      close_section();
      in_header = false;
      current = text;
      rows = 0;
      continue;
    }
    rows++;
    if (current == BondgranReference::SECTION) {
      long long id;
      std::string why = reference_row(text, id);
      if (why.empty() && !ids.insert(id).second) why = fmt::format("atom {} has a second row", id);
      if (!why.empty())
        problem = fmt::format("{}:{}: section {}: {}: '{}'", file, number, current, why, text);
    }
  }
  close_section();
  const bool failed = gz ? pclose(fp) != 0 : ferror(fp) != 0;
  if (!gz) fclose(fp);
  if (problem.empty() && failed) problem = fmt::format("reading {} failed", file);
  if (problem.empty() && natoms < 0)
    problem = fmt::format("{}: no 'N atoms' line in the header: not a LAMMPS data file", file);
  return problem;
}

void BondgranWriteData::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "bondgran/write_data needs: FILE [write_data keywords ...]");
  const std::string file = arg[0], part = file + ".part";
  std::vector<char *> args(arg, arg + narg);
  std::string target = part;
  args[0] = &target[0];
  try {
    WriteData(lmp).command((int) args.size(), args.data());
  } catch (std::exception &e) {    // {fmt} throws when a write fails
    error->one(FLERR, "bondgran/write_data: writing {} failed: {} (disk full?)", part,
               e.what());
  }
  std::string problem;
  if (comm->me == 0) {
    problem = bondgran_check_data_file(part);
    if (problem.empty() && rename(part.c_str(), file.c_str()) != 0)
      problem = fmt::format("cannot rename {} to {}: {}", part, file, utils::getsyserror());
  }
  BondgranUtil::error_all_if(lmp, !problem.empty(),
                             "bondgran/write_data: " + problem + " (disk full?)", FLERR);
}
