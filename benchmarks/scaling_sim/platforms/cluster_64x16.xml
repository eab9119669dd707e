<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- A cluster: 64 nodes x 16 cores on a non-blocking two-level fat tree of
     100 Gb/s links (InfiniBand EDR class); README.md, "Platforms".
     topo_parameters "2;8,8;1,8;1,1": 8 leaf switches of 8 nodes, each leaf
     up to all 8 spine switches, one link per connection (full bisection).
     Link latency 0.25 us: a message crosses 2 links within a leaf (0.5 us)
     and 4 across the spine (1.0 us end to end), the order of the MPI
     ping-pong latency published for EDR (about 1 us); 12.5 GB/s = 100 Gb/s.
     Inside a node (loopback): this machine's shared-memory figures,
     measured by pingpong.c (0.14 us, 4.5 GB/s; this_machine.xml).
     Cores: speed 1 Gf with smpi/host-speed:1Gf, i.e. each core as fast as
     one core of this machine, no memory-bandwidth contention modelled. -->
<platform version="4.1">
  <cluster id="fat_tree" prefix="node-" suffix="" radical="0-63" speed="1Gf" core="16"
           bw="12.5GBps" lat="0.25us" loopback_bw="4.5GBps" loopback_lat="0.14us"
           topology="FAT_TREE" topo_parameters="2;8,8;1,8;1,1"/>
</platform>
