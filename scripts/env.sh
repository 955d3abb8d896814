# Source me (bash): `source scripts/env.sh`. Puts the venv, the ROS 2 wheels and the colcon
# workspace (install/) on this shell's paths, so node executables and `import salamander_msgs` work.
# LD_LIBRARY_PATH for the generated message libraries must be set before Python starts, which is
# why tests and nodes run from a shell that sourced this file.
_SAL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ -z "${VIRTUAL_ENV:-}" || "$VIRTUAL_ENV" != "$_SAL_ROOT/.venv" ]]; then
  # shellcheck disable=SC1091
  source "$_SAL_ROOT/.venv/bin/activate"
fi
case ":${AMENT_PREFIX_PATH:-}:" in *":$_SAL_ROOT/.venv:"*) ;; *)
  export AMENT_PREFIX_PATH="$_SAL_ROOT/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}";; esac
case ":${CMAKE_PREFIX_PATH:-}:" in *":$_SAL_ROOT/.venv:"*) ;; *)
  export CMAKE_PREFIX_PATH="$_SAL_ROOT/.venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}";; esac
if [[ -f "$_SAL_ROOT/install/setup.bash" ]]; then
  # shellcheck disable=SC1091
  source "$_SAL_ROOT/install/setup.bash"
else
  echo "env.sh: $_SAL_ROOT/install/setup.bash missing; run scripts/setup.sh first" >&2
fi
# Jazzy defaults to SUBNET discovery; stay on this machine unless the lab says otherwise.
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
unset _SAL_ROOT
