#!/bin/bash
# usage: build.sh name.cpp
cd /work/wt-verify
OBJS=$(find build/CMakeFiles/scribesph_lib.dir/src -name '*.o' | grep -v '/app/main' )
g++ -std=c++20 -O2 -fopenmp -Isrc -Itests docs/verification_drivers/$1.cpp $OBJS -o /tmp/$1 -ltomlplusplus -lfmt 2>&1 | grep -v "^$" | head -20
