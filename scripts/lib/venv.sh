# Sourced by scripts/demo and scripts/test: make (once) and enter the project's virtual environment
# .venv, so pointbot never pip-installs into the system's python (Debian and Ubuntu refuse that:
# PEP 668, "externally managed"). Usage: ensure_venv EXTRAS   (e.g. "" or "dev").

# Runs a command as root: directly when we are root, else through sudo, else fails with a message.
as_root() {
  if [ "$(id -u)" -eq 0 ]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1; then
    sudo "$@"
  else
    echo "error: '$*' needs root, and sudo is not installed. Run it as root, then rerun $0." >&2
    return 1
  fi
}

# Installs Debian/Ubuntu packages with apt-get (quietly, no prompts).
apt_install() {
  if ! command -v apt-get >/dev/null 2>&1; then
    echo "error: need the package(s) $*, and this is not a Debian/Ubuntu system (no apt-get)." >&2
    echo "       Install them with your system's package manager, then rerun $0." >&2
    return 1
  fi
  echo "installing $* (apt-get) ..." >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
}

# True when `python3 -m venv` can work: Debian's own python ships venv without ensurepip (it is in
# the python3-venv package).
venv_supported() {
  python3 -c 'import ensurepip, venv' >/dev/null 2>&1 \
    && python3 -m ensurepip --version >/dev/null 2>&1
}

ensure_venv() {
  local extras="${1:-}" spec="." stamp
  [ -n "$extras" ] && spec=".[$extras]"
  if ! command -v python3 >/dev/null 2>&1; then
    echo "error: python3 not found; pointbot needs Python 3.11 or newer." >&2
    return 1
  fi
  if ! python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
    echo "error: $(command -v python3) is Python $(python3 -V 2>&1); pointbot needs 3.11 or newer." >&2
    return 1
  fi
  if [ ! -x .venv/bin/python3 ] || ! .venv/bin/python3 -c 'import sys' >/dev/null 2>&1; then
    if ! venv_supported; then
      echo "$(command -v python3) cannot create virtual environments (no ensurepip)." >&2
      apt_install python3-venv
    fi
    rm -rf .venv
    echo "creating the project environment .venv ($(python3 -V 2>&1)) ..." >&2
    python3 -m venv .venv
  fi
  # Reinstall only when pyproject.toml changed or extras are asked for that are not installed
  # (the demo needs none, so it reuses what scripts/test installed).
  stamp="$(cksum <pyproject.toml | cut -d' ' -f1)-$extras"
  installed="$(cat .venv/.pointbot-installed 2>/dev/null || true)"
  if [ "$installed" != "$stamp" ] && { [ -n "$extras" ] || [ "${installed%-*}" != "${stamp%-*}" ]; }; then
    echo "installing pointbot$([ -n "$extras" ] && echo "[$extras]") into .venv ..." >&2
    .venv/bin/python3 -m pip install -q --disable-pip-version-check --upgrade pip
    .venv/bin/python3 -m pip install -q --disable-pip-version-check -e "$spec"
    echo "$stamp" >.venv/.pointbot-installed
  fi
  export VIRTUAL_ENV="$PWD/.venv"
  export PATH="$VIRTUAL_ENV/bin:$PATH"
}
