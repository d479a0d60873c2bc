# pal_can hot paths: the udpmc codec and the bus-load bit count (canbus stat runs it per frame).
cleaning_benchmark(bench_pal_can SOURCES bench_can.cpp DEPS pal_can)
