# Benchmarks (tools/bench/README.md). flexrom_bench_modes: times the SOL 103 path on a deck and
# exports the a-set K, M to HDF5 so that tools/bench/peer_eigsh.py solves the same matrices.
add_executable(flexrom_bench_modes bench_modes.cpp)
target_link_libraries(flexrom_bench_modes PRIVATE flexrom::core fmt::fmt)
target_compile_options(flexrom_bench_modes PRIVATE ${flexrom_warnings})

# flexrom_bench_cb: times the Craig–Bampton reduction (tools/bench/run_cb_bench.sh) and exports the
# same a-set matrices for tools/bench/peer_cb.py.
add_executable(flexrom_bench_cb bench_cb.cpp)
target_link_libraries(flexrom_bench_cb PRIVATE flexrom::rom fmt::fmt)
target_compile_options(flexrom_bench_cb PRIVATE ${flexrom_warnings})
# flexrom_bench_transfer: spring-beam load transfer at the paper's size (67,818 cells x 1446 steps
# onto 64 nodes) against the machine's dgemm and the naive per-cell, per-step solve (same run).
add_executable(flexrom_bench_transfer bench_transfer.cpp)
target_link_libraries(flexrom_bench_transfer PRIVATE flexrom::rom fmt::fmt ${BLAS_LIBRARIES})
target_compile_options(flexrom_bench_transfer PRIVATE ${flexrom_warnings})
