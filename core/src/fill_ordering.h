#pragma once
// Fill-reducing ordering by METIS on the grid graph (private to core; used by factorization.cpp).
//
// A shell or beam model has six coupled DOFs per grid (three for solids): their columns of K
// share one sparsity pattern. METIS on the DOF graph spends its time on 36 edges for every
// grid-to-grid coupling; on the compressed graph (one vertex per group of DOFs with identical
// columns) it sees one, and gives the same separators ~10× faster (measured on the 1M-DOF wing
// box: CHOLMOD's own METIS ordering of the DOF graph took 12 s of a 15.7 s analysis).
#include <cholmod.h>

#include <vector>

namespace flexrom::core::detail {

// Groups of consecutive DOFs with identical columns, read from the lower triangle (CSC, rows
// sorted): j and j+1 belong together when column j is {j} ∪ column j+1. Returns the first
// column of every group and, last, n.
std::vector<long> supervariables(const cholmod_sparse& lower);

// The DOF permutation (new → old, as CHOLMOD's Perm) from METIS nested dissection of the
// compressed graph, each group's DOFs kept together in their order. Empty if METIS failed.
std::vector<long> grid_graph_metis(const cholmod_sparse& lower, cholmod_common& common);

}  // namespace flexrom::core::detail
