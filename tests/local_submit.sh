#!/usr/bin/env bash
# Stand-in for a batch scheduler's submit command (the cluster-generic executor appends the
# job script): run the job as a separate background process and print its id as the job id.
nohup bash "$1" > "$1.out" 2>&1 &
echo $!
