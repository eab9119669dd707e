<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- This machine: one host, 2 cores, shared memory (README.md, "Platforms").
     speed 1 Gf with the run's smpi/host-speed:1Gf: a compute burst measured
     t s here lasts t s on the simulated core.
     loopback: Open MPI's shared-memory transport (vader) measured here by
     pingpong.c (mpiexec -n 2 build-S/benchmarks/scaling_sim/pingpong):
     0.14 us one way for 8 B..128 B, 4.5 GB/s at 2 MiB (best of 5). -->
<platform version="4.1">
  <zone id="this_machine" routing="Full">
    <host id="h0" speed="1Gf" core="2"/>
    <link id="loopback" bandwidth="4.5GBps" latency="0.14us" sharing_policy="FATPIPE"/>
    <route src="h0" dst="h0"><link_ctn id="loopback"/></route>
  </zone>
</platform>
