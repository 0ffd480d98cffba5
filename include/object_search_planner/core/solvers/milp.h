// What the CBC-based solvers say about a MILP solve without naming a CBC or Coin type: the
// outcome's status and the faults tests inject into CBC's child. The CBC driver itself
// (src/core/solvers/cbc_milp.h) is internal to the solvers library, which links CBC privately.
#pragma once

namespace osp {

enum class MilpStatus { Optimal, Feasible, Infeasible, NoSolution };

/// For tests of the isolation: CBC's child aborts, raises SIGSEGV or hangs before solving.
enum class CbcFault { None, Abort, Segfault, Hang };

struct SolveOptions;
/// The fault SolveOptions::inject_cbc_fault asks for; throws InputError for an unknown name.
CbcFault cbcFault(const SolveOptions& options);

}  // namespace osp
