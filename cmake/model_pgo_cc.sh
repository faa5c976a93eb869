#!/bin/sh
# model_pgo_cc.sh COMPILER ARGS...: compiles an object of the model's training twin under the
# name of the model's own object (cmake/model_pgo.cmake). GCC identifies a function of internal
# linkage in its counts by the object's auxiliary name (-dumpbase), so the twin's counts fit
# the model's functions only if both objects carry one name. The counts are written there too.
previous=""
base=""
for argument in "$@"; do
    if [ "$previous" = "-o" ]; then
        base=$(printf '%s\n' "$argument" |
            sed -e 's|handd_model_training\.dir/|handd_model.dir/|' -e 's|\.o$||')
    fi
    previous=$argument
done
if [ -z "$base" ]; then
    echo "model_pgo_cc.sh: no -o in the compile command" >&2
    exit 2
fi
exec "$@" -dumpbase "$base"
