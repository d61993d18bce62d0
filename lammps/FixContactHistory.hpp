#pragma once
// fix fracviz/history: the contacts' state carried with their atoms (lammps/ContactSlots.hpp). The
// pair style creates it (ID FRACVIZ_HISTORY); it is not meant for an input script.
//
// - Between ranks: an atom that moves takes its slots along (pack_exchange). Before each exchange
//   the slots of pairs on one rank are copied to the higher-tag atom too, so that each atom has its
//   own copy if the two part; after the new list is built, a pair on one rank keeps only the
//   lower-tag atom's copy.
// - Restarts: write_restart stores each atom's slots, and those its lower-tag partners on the
//   same rank hold for it, so a restart on any number of ranks finds every copy it needs.
// - With friction, post_force (and setup) solves the step's held contacts (PairFractional::
//   holdContacts) once every other force is on the atoms: it is the last fix to add forces (init
//   refuses a later one), and it first sends each ghost its owner's force, torque and count of
//   held contacts.
// - end_of_step applies the stick impulses of the step's Def. 3 ends (after the final half kick,
//   as the packing engine does); post_run writes the collision log.
#include "lammps/ContactSlots.hpp"

#include <fix.h>

#include <cstdio>
#include <vector>

namespace fracviz::lammps {

class PairFractional;

class FixContactHistory : public LAMMPS_NS::Fix {
 public:
  static constexpr const char* id = "FRACVIZ_HISTORY";
  static constexpr const char* style = "fracviz/history";

  FixContactHistory(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixContactHistory() override;
  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void end_of_step() override;
  void post_run() override;
  void write_restart(FILE* fp) override;  // the pair style's clock (PairFractional::timeAt)
  void restart(char* buf) override;

  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int i) override;
  int maxsize_restart() override;
  double memory_usage() override;

  AtomContacts& of(int i) { return contacts_[static_cast<std::size_t>(i)]; }

 private:
  PairFractional& pair() const;
  bool direct(int i, int j) const;
  // The slots as doubles: [count of doubles, count of bytes, bytes...] (LAMMPS's per-atom buffers).
  std::vector<double> packed(const AtomContacts& slots, const AtomContacts* extra = nullptr) const;
  AtomContacts unpacked(const double* buf) const;
  ContactSlot copyOf(const ContactSlot& s) const;
  // For write_restart: the slots of the same-rank pairs that a lower-tag atom holds for atom i.
  void gatherHeldFor();

  std::vector<AtomContacts> contacts_;     // by local atom index, nmax long
  std::vector<AtomContacts> restartExtra_;  // gatherHeldFor's, by local atom index
};

}  // namespace fracviz::lammps
