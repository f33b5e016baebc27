/* bondgran: lmp_bondgran, Debian's LAMMPS with the bondgran styles; same command line as lmp.

   LAMMPS prints its -h style lists from the headers it was compiled with and exits in its
   constructor, before any style can be registered; so for -h this program runs itself with the
   plain help, adds the bondgran styles to the lists and prints the result.

   It also defines the index variable `inputs` as the folder of the -in script (unless the
   command line gives it), so that a script includes its companions ('include
   ${inputs}/material.in') from wherever it is run. */

#include "register.h"

#include "input.h"
#include "lammps.h"
#include "variable.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <climits>
#include <cstring>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace LAMMPS_NS;

static constexpr const char *PLAIN_HELP = "BONDGRAN_PLAIN_HELP";

static bool asks_for_help(int argc, char **argv)
{
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "-help") == 0) return true;
  return false;
}

// LAMMPS's help text with the bondgran styles appended to their lists ("* Pair styles:" ...,
// each list ends at the first blank line after its entries), in its 16-column layout
static std::string with_bondgran_styles(const std::string &help)
{
  std::string out, kind;
  size_t pos = 0;
  bool in_entries = false;
  while (pos < help.size()) {
    size_t end = help.find('\n', pos);
    if (end == std::string::npos) end = help.size();
    const std::string line = help.substr(pos, end - pos);
    pos = end + 1;
    if (line.compare(0, 2, "* ") == 0) {
      kind = line.substr(2);
      while (!kind.empty() && (kind.back() == ':' || kind.back() == ' ')) kind.pop_back();
      in_entries = false;
    } else if (!kind.empty() && !line.empty()) {
      in_entries = true;
    } else if (in_entries && line.empty()) {
      std::string ours;
      for (int s = 0; s < BONDGRAN_NSTYLES; s++)
        if (kind == BONDGRAN_STYLES[s].kind) {
          std::string name = BONDGRAN_STYLES[s].name;
          ours += name + std::string(name.size() < 16 ? 16 - name.size() : 1, ' ');
        }
      if (!ours.empty()) out += ours + "(bondgran)\n";
      kind.clear();
      in_entries = false;
    }
    out += line + "\n";
  }
  return out;
}

static int help_with_bondgran_styles(char **argv)
{
  int fds[2];
  if (pipe(fds) != 0) return 1;
  const pid_t child = fork();
  if (child == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    setenv(PLAIN_HELP, "1", 1);
    execv("/proc/self/exe", argv);
    _exit(127);
  }
  close(fds[1]);
  std::string help;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof(buf))) > 0) help.append(buf, n);
  close(fds[0]);
  int status = 1;
  waitpid(child, &status, 0);
  fputs(with_bondgran_styles(help).c_str(), stdout);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// the folder of the script given with -in (or -i), or empty
static std::string script_folder(int argc, char **argv)
{
  for (int i = 1; i + 1 < argc; i++)
    if (strcmp(argv[i], "-in") == 0 || strcmp(argv[i], "-i") == 0) {
      char resolved[PATH_MAX];
      if (!realpath(argv[i + 1], resolved)) return std::string();
      std::string path(resolved);
      return path.substr(0, path.find_last_of('/'));
    }
  return std::string();
}

int main(int argc, char **argv)
{
  if (asks_for_help(argc, argv) && !getenv(PLAIN_HELP)) return help_with_bondgran_styles(argv);
  MPI_Init(&argc, &argv);
  auto *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  bondgran_register(lmp);
  // an index variable keeps its first value: a -var inputs of the command line wins
  const std::string folder = script_folder(argc, argv);
  if (!folder.empty()) {
    // as LAMMPS's constructor defines a -var (the folder's name may hold spaces)
    char name[] = "inputs";
    std::vector<char> value(folder.begin(), folder.end());
    value.push_back('\0');
    char *values[] = {value.data()};
    lmp->input->variable->set(name, 1, values);
  }
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
