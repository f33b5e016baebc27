/* bondgran: data files, checked.

   bondgran/read_data FILE [read_data keywords ...]
     read_data FILE ... with the stores' sections routed to their stores (bondgran_store.h: fix
     bgref NULL "Bond Reference Positions", and fix bgquat NULL "Bond Orientations" if the file
     has the spheres' orientations), which it creates if missing, and with special_bonds
     lj/coul 0 1 1 where the weights are LAMMPS's defaults, after checking the file: LAMMPS's own
     readers trust the row counts of the header, so a truncated file is misread ("Incorrect atom
     format"), and fix property/atom's reader hangs on a non-finite value on more than one rank
     and crashes on a short section. Rank 0 reads the file once: every section must hold as many
     complete rows as the header announces, and every store's row must be "ID x y z" ("ID w x y
     z", a unit quaternion) with a new positive ID and finite numbers. The first problem stops
     the command with its line.

   bondgran/write_data FILE [write_data keywords ...]
     write_data into FILE.part, which is checked as above and renamed to FILE only when complete:
     a full disk makes LAMMPS's writer throw or stop short, and a kill leaves a partial file;
     neither may leave a file under the name a later stage reads.

   See doc/bondgran_read_data.md and doc/bondgran_write_data.md. */

#include "bondgran_data_file.h"

#include "bondgran_reference.h"
#include "bondgran_store.h"
#include "bondgran_util.h"

#include "atom.h"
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
#include <unistd.h>
#include <vector>

using namespace LAMMPS_NS;

namespace {
bool sphere_bond_rows(LAMMPS *lmp);
}

/* The orientations' section, read apart: the file without it into a temporary file for
   read_data (whose 2021 version skips the keyword that follows a fix's section, so that a file
   cannot hold two such sections), and its rows, "ID w x y z", kept. Rank 0 only. */

static std::string split_orientations(const std::string &file, std::string &stripped,
                                      std::vector<double> &rows)
{
  const bool gz = file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0;
  FILE *in = gz ? popen(("gzip -dc '" + file + "'").c_str(), "r") : fopen(file.c_str(), "r");
  if (!in) return fmt::format("cannot open {}: {}", file, utils::getsyserror());
  char name[] = "/tmp/bondgran-read-data-XXXXXX";
  const int fd = mkstemp(name);
  FILE *out = fd >= 0 ? fdopen(fd, "w") : nullptr;
  if (!out) {
    gz ? pclose(in) : fclose(in);
    return fmt::format("cannot write a temporary copy of {} into /tmp: {}", file,
                       utils::getsyserror());
  }
  stripped = name;
  const std::string section = BondgranStore::ORIENTATION.section;
  std::vector<char> line(1 << 16);
  bool inside = false;
  while (fgets(line.data(), (int) line.size(), in)) {
    std::string text(line.data(), strcspn(line.data(), "#"));
    const size_t a = text.find_first_not_of(" \t\r\n"), b = text.find_last_not_of(" \t\r\n");
    text = a == std::string::npos ? std::string() : text.substr(a, b - a + 1);
    const bool keyword = !text.empty() && !(isdigit((unsigned char) text[0]) ||
                                            strchr("+-.", text[0]));
    if (keyword) inside = text == section;
    if (!inside) {
      fputs(line.data(), out);
    } else if (!keyword && !text.empty()) {
      double id, q[4];
      sscanf(text.c_str(), "%lf %lf %lf %lf %lf", &id, &q[0], &q[1], &q[2], &q[3]);
      rows.insert(rows.end(), {id, q[0], q[1], q[2], q[3]});
    }
  }
  gz ? pclose(in) : fclose(in);
  if (fclose(out) != 0) return fmt::format("writing the temporary copy of {} failed", file);
  return "";
}

void BondgranReadData::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "bondgran/read_data needs: FILE [read_data keywords ...]");
  bool orientations = false;
  std::string problem = comm->me == 0
      ? bondgran_check_data_file(arg[0], sphere_bond_rows(lmp), &orientations)
      : std::string();
  BondgranUtil::error_all_if(lmp, !problem.empty(), "bondgran/read_data: " + problem, FLERR);
  int with_orientations = orientations;
  MPI_Bcast(&with_orientations, 1, MPI_INT, 0, world);
  std::string stripped;
  std::vector<double> rows;
  if (with_orientations && comm->me == 0) problem = split_orientations(arg[0], stripped, rows);
  BondgranUtil::error_all_if(lmp, !problem.empty(), "bondgran/read_data: " + problem, FLERR);

  // before read_data builds the special lists, and the store its section goes to
  BondgranUtil::ensure_special_bonds(lmp, "bondgran/read_data");
  BondgranReference::require(lmp, "bondgran/read_data");
  std::vector<char *> args(arg, arg + narg);
  std::string fix_id = BondgranReference::FIX_ID, none = "NULL",
              section = BondgranReference::SECTION, keyword = "fix";
  for (std::string *s : {&keyword, &fix_id, &none, &section}) args.push_back(&(*s)[0]);
  // every rank names the stripped copy, which rank 0 alone reads
  std::string path = with_orientations ? "/tmp/bondgran-stripped" : std::string(arg[0]);
  if (with_orientations) {
    int n = (int) stripped.size();
    MPI_Bcast(&n, 1, MPI_INT, 0, world);
    path.resize(n);
    if (comm->me == 0) path = stripped;
    MPI_Bcast(&path[0], n, MPI_CHAR, 0, world);
    args[0] = &path[0];
  }
  ReadData(lmp).command((int) args.size(), args.data());
  if (with_orientations && comm->me == 0) unlink(stripped.c_str());
  BondgranReference::require(lmp, "bondgran/read_data");    // the box exists: now its writer
  if (!with_orientations) return;

  // the orientations, to the ranks that own their atoms
  BondgranStore::ORIENTATION.require(lmp, "bondgran/read_data");
  double **q = atom->darray[BondgranStore::ORIENTATION.index(lmp, "bondgran/read_data")];
  long long count = (long long) rows.size();
  MPI_Bcast(&count, 1, MPI_LONG_LONG, 0, world);
  constexpr long long CHUNK = 5 * 65536;
  std::vector<double> chunk;
  for (long long first = 0; first < count; first += CHUNK) {
    const int n = (int) MIN(CHUNK, count - first);
    chunk.assign(n, 0.0);
    if (comm->me == 0) std::copy(rows.begin() + first, rows.begin() + first + n, chunk.begin());
    MPI_Bcast(chunk.data(), n, MPI_DOUBLE, 0, world);
    for (int k = 0; k < n; k += 5) {
      const int i = atom->map((tagint) chunk[k]);
      if (i < 0 || i >= atom->nlocal) continue;
      for (int c = 0; c < 4; c++) q[i][c] = chunk[k + 1 + c];
    }
  }
}

namespace {

// Atoms rows of atom_style hybrid sphere bond, 'id type x y z diameter density molecule', and
// bonds are what this instance reads
bool sphere_bond_rows(LAMMPS *lmp)
{
  return utils::strmatch(lmp->atom->atom_style, "^hybrid") && lmp->atom->radius_flag &&
      lmp->atom->molecular == Atom::MOLECULAR;
}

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

// an Atoms row 'id type x y z diameter density molecule [ix iy iz]': finite numbers, a positive
// ID, diameter and density; else why not
std::string atoms_row(const std::string &text, long long &id)
{
  const std::vector<std::string> words = utils::split_words(text);
  if (words.size() != 8 && words.size() != 11)
    return fmt::format("expected 'id type x y z diameter density molecule' (8 values, or 11 "
                       "with image flags), got {}", words.size());
  char *end;
  id = strtoll(words[0].c_str(), &end, 10);
  if (*end || id <= 0) return "the first value must be a positive atom ID";
  const char *names[] = {"x", "y", "z", "diameter", "density"};
  for (int k = 0; k < 5; k++) {
    const double v = strtod(words[2 + k].c_str(), &end);
    if (*end || !std::isfinite(v))
      return fmt::format("{} = {} is not a finite number", names[k], words[2 + k]);
    if (k >= 3 && !(v > 0.0))
      return fmt::format("{} = {} must be > 0", names[k], words[2 + k]);
  }
  return "";
}

// a Bonds row 'n type atom1 atom2' with positive atom IDs of two different atoms
std::string bonds_row(const std::string &text, long long &a, long long &b)
{
  const std::vector<std::string> words = utils::split_words(text);
  if (words.size() != 4)
    return fmt::format("expected 'n type atom1 atom2' (4 values), got {}", words.size());
  char *end1, *end2;
  a = strtoll(words[2].c_str(), &end1, 10);
  b = strtoll(words[3].c_str(), &end2, 10);
  if (*end1 || *end2 || a <= 0 || b <= 0) return "the atoms of a bond must be positive atom IDs";
  if (a == b) return fmt::format("atom {} is bonded to itself", a);
  return "";
}

// a store's row (bondgran_store.h): "ID v1 .. vN" with a positive integer ID and N finite
// numbers (an orientation a unit quaternion), else why not
std::string store_row(const std::string &text, const BondgranStore &store, long long &id)
{
  const bool orientation = &store == &BondgranStore::ORIENTATION;
  const std::string layout = orientation ? "'ID w x y z' (5 numbers)" : "'ID x y z' (4 numbers)";
  char *end;
  const char *p = text.c_str();
  id = strtoll(p, &end, 10);
  if (end == p || (*end && !isspace((unsigned char) *end)) || id <= 0)
    return "the first value must be a positive atom ID";
  double norm = 0.0;
  for (int d = 0; d < store.columns; d++) {
    p = end;
    const double v = strtod(p, &end);
    if (end == p) return "expected " + layout;
    if (!std::isfinite(v))
      return orientation ? "the orientation is not finite" : "the reference position is not finite";
    norm += v * v;
  }
  while (*end && isspace((unsigned char) *end)) end++;
  if (*end) return "expected " + layout + ", got more";
  if (orientation && fabs(sqrt(norm) - 1.0) > 1e-6)
    return fmt::format("the orientation's length is {}, not 1 (a unit quaternion)", sqrt(norm));
  return "";
}

}    // namespace

std::string LAMMPS_NS::bondgran_check_data_file(const std::string &file, bool sphere_bond,
                                                bool *orientations)
{
  if (orientations) *orientations = false;
  const bool gz = file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0;
  FILE *fp = gz ? popen(("gzip -dc '" + file + "'").c_str(), "r") : fopen(file.c_str(), "r");
  if (!fp) return fmt::format("cannot open {}: {}", file, utils::getsyserror());

  // rows each section must hold, from the header counts
  std::map<std::string, long long> expected;
  long long natoms = -1;
  std::string current, problem;
  long long rows = 0, number = 0, section_line = 0, last_row = 0;
  bool in_header = true, atoms_read = false;
  std::map<std::string, std::unordered_set<long long>> ids;    // of each store's section
  std::unordered_set<long long> atom_ids;
  std::vector<long long> later_bonds;    // atom1 atom2 line of bonds read before the atoms
  std::vector<char> line(1 << 16);

  auto close_section = [&]() {
    if (current.empty() || !problem.empty()) return;
    auto it = expected.find(current);
    if (it != expected.end() && rows != it->second)
      problem = fmt::format("{}:{}: section {} (line {}) has {} rows, the header announces {}: "
                            "the file is truncated or malformed (write it again)", file,
                            rows < it->second ? last_row + 1 : last_row, current, section_line,
                            rows, it->second);
    if (current == "Atoms") atoms_read = true;
  };
  auto missing_atom = [&](long long a, long long b, long long at) {
    for (long long atom : {a, b})
      if (!atom_ids.count(atom))
        return fmt::format("{}:{}: section Bonds: a bond to atom {}, which the Atoms section "
                           "does not have", file, at, atom);
    return std::string();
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
          expected["Atoms"] = expected["Velocities"] = expected[BondgranReference::SECTION] =
              expected[BondgranStore::ORIENTATION.section] = n;
        } else if (rest == "bonds") {
          expected["Bonds"] = n;
        }
      }
      continue;
    }
    if (!is_row(text)) {    // a section keyword
      close_section();
      if (text.substr(0, text.find_first_of(" \t#")) == BondgranReference::FIX_ID) {
        problem = fmt::format(
            "{}:{}: section {} holds the reference positions as bondgran wrote them before its "
            "section became '{}' (fix property/atom's 6 digits, which pre-stress every bond by "
            "their rounding). Bond the pack again (./bondgran bond PACK, or bondgran/create), or "
            "keep these bonds by renaming the section: sed -i 's/^{}$/{}/' {}", file, number,
            text, BondgranReference::SECTION, BondgranReference::FIX_ID,
            BondgranReference::SECTION, file);
        break;
      }
      in_header = false;
      current = text;
      if (orientations && current == BondgranStore::ORIENTATION.section) *orientations = true;
      rows = 0;
      section_line = last_row = number;
      continue;
    }
    rows++;
    last_row = number;
    std::string why;
    const BondgranStore *store = current == BondgranReference::SECTION ? &BondgranStore::REFERENCE
        : current == BondgranStore::ORIENTATION.section                  ? &BondgranStore::ORIENTATION
                                                                          : nullptr;
    if (store) {
      long long id;
      why = store_row(text, *store, id);
      if (why.empty() && !ids[store->name].insert(id).second)
        why = fmt::format("atom {} has a second row", id);
    } else if (sphere_bond && current == "Atoms") {
      long long id;
      why = atoms_row(text, id);
      if (why.empty() && !atom_ids.insert(id).second)
        why = fmt::format("atom {} has a second row", id);
    } else if (sphere_bond && current == "Bonds") {
      long long a = 0, b = 0;
      why = bonds_row(text, a, b);
      if (why.empty() && atoms_read) {
        problem = missing_atom(a, b, number);
      } else if (why.empty()) {
        later_bonds.insert(later_bonds.end(), {a, b, number});
      }
    }
    if (!why.empty() && problem.empty())
      problem = fmt::format("{}:{}: section {}: {}: '{}'", file, number, current, why, text);
  }
  close_section();
  for (size_t k = 0; problem.empty() && k < later_bonds.size(); k += 3)
    problem = missing_atom(later_bonds[k], later_bonds[k + 1], later_bonds[k + 2]);
  const bool failed = gz ? pclose(fp) != 0 : ferror(fp) != 0;
  if (!gz) fclose(fp);
  if (problem.empty() && failed) problem = fmt::format("reading {} failed", file);
  if (problem.empty() && natoms < 0)
    problem = fmt::format("{}: no 'N atoms' header line: not a LAMMPS data file", file);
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
    problem = bondgran_check_data_file(part, sphere_bond_rows(lmp));
    if (problem.empty() && rename(part.c_str(), file.c_str()) != 0)
      problem = fmt::format("cannot rename {} to {}: {}", part, file, utils::getsyserror());
  }
  BondgranUtil::error_all_if(lmp, !problem.empty(),
                             "bondgran/write_data: " + problem + " (disk full?)", FLERR);
}
