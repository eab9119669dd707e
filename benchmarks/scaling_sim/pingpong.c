/* pingpong: half the round-trip time of a message between ranks 0 and 1,
 * for sizes 8 B .. 4 MiB (the loopback of platforms/this_machine.xml comes
 * from its Open MPI run here; under SMPI it checks the platform file).
 *   mpiexec -n 2 pingpong   ->  bytes,s_one_way,bytes_per_s  (rank 0) */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank, n;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  if (n != 2) {
    if (rank == 0) fprintf(stderr, "pingpong: run on 2 ranks\n");
    MPI_Finalize();
    return 2;
  }
  const int maxb = 1 << 22;
  char *buf = malloc(maxb);
  for (int i = 0; i < maxb; i++) buf[i] = (char)i;
  if (rank == 0) printf("bytes,s_one_way,bytes_per_s\n");
  for (int b = 8; b <= maxb; b *= 4) {
    const int reps = b < 65536 ? 2000 : 100;
    double best = 1e30;
    for (int trial = 0; trial < 5; trial++) { /* the best of 5: the least disturbed */
      MPI_Barrier(MPI_COMM_WORLD);
      const double t0 = MPI_Wtime();
      for (int r = 0; r < reps; r++) {
        if (rank == 0) {
          MPI_Send(buf, b, MPI_CHAR, 1, 0, MPI_COMM_WORLD);
          MPI_Recv(buf, b, MPI_CHAR, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        } else {
          MPI_Recv(buf, b, MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          MPI_Send(buf, b, MPI_CHAR, 0, 0, MPI_COMM_WORLD);
        }
      }
      const double t = (MPI_Wtime() - t0) / (2.0 * reps);
      if (t < best) best = t;
    }
    if (rank == 0) printf("%d,%.4e,%.4e\n", b, best, b / best);
  }
  free(buf);
  MPI_Finalize();
  return 0;
}
