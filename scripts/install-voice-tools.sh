#!/usr/bin/env bash
# Debian's espeak-ng and sox (spoken test recordings, bench voice) and PortAudio (the console's
# microphone through sounddevice) for the voice commands (multibot/voice, tests/voice).
set -euo pipefail
if command -v espeak-ng >/dev/null && command -v sox >/dev/null \
    && ldconfig -p | grep -q libportaudio.so.2; then
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
echo "==> installing espeak-ng, sox and PortAudio for the voice tests"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends espeak-ng sox libportaudio2 >/dev/null
espeak-ng --version
