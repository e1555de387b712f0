# Snakemake profile for a Slurm cluster (Snakemake >= 7.19 has the executor
# built in): one job per stage; the orbits sweep asks for [sweep] ranks MPI
# tasks and is launched with srun. Set your partition and account below
# (or with --default-resources on the command line). Not exercised in CI:
# the development machine has no Slurm.
slurm: true
jobs: 100
rerun-incomplete: true
printshellcmds: true
latency-wait: 60
default-resources:
  - slurm_partition=compute
  - slurm_account=none
  - runtime=120
  - mem_mb=16000
set-resources:
  - hydro:runtime=720
  - nbody:runtime=360
config:
  - mpi=srun
