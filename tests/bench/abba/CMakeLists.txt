# ABBA benchmark: sparse core vs the straightforward dense implementation, which lives
# with the unit tests (tests/robots/abba, target abba_dense_reference) as their oracle.
cleaning_benchmark(abba_bench SOURCES abba_bench.cpp DEPS abba_dense_reference)
