# benchmarks are added with the stages
