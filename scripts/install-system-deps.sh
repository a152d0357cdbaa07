#!/usr/bin/env bash
# Installs the Debian packages fogcal's tests and workbench need at run time that a
# fresh machine may lack. Building needs none: X11, Wayland, EGL/GL and Vulkan are
# loaded at run time. Safe to run repeatedly; does nothing where the packages are there.
set -euo pipefail
# The workbench's image snapshot tests (tests/integration/gui.rs) render with wgpu on the CPU:
# EGL and Mesa's software OpenGL driver (llvmpipe), or Mesa's Vulkan driver (lavapipe).
pkgs=(libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libvulkan1 mesa-vulkan-drivers)
# The calibration report's print test (tests/integration/report_print.rs) prints the HTML
# report to PDF with headless Chromium, then counts its pages (pdfinfo) and rasterises
# page 1 (pdftoppm) to check that it is not blank.
pkgs+=(chromium poppler-utils)
# The firmware tests (tests/integration/firmware_record.rs) build the C evaluator for a
# Cortex-M4F (arm-none-eabi-gcc, -size, -nm; newlib for its headers) and for ARM
# hard-float Linux (with its C library's headers), and run the vectors under qemu-arm.
pkgs+=(gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi)
pkgs+=(gcc-arm-linux-gnueabihf libc6-dev-armhf-cross qemu-user)
if [ ${#pkgs[@]} -eq 0 ]; then exit 0; fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if ! command -v apt-get >/dev/null; then
  echo "install-system-deps: please install: ${missing[*]}" >&2
  exit 1
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
