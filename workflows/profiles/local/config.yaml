# Snakemake profile: run on this machine with every core (docs/workflows.md).
cores: all
rerun-incomplete: true
printshellcmds: true
keep-going: false
latency-wait: 5
