#!/bin/sh
# Install the unpacked OTM bundle for the current user (no root needed):
#   ~/.local/opt/otm/      the program folder
#   ~/.local/bin/otm       a link to it (the command line)
#   a menu entry, the icon, and .otm files opening in OTM.
# Uninstall: rm -rf ~/.local/opt/otm ~/.local/bin/otm \
#   ~/.local/share/applications/otm.desktop ~/.local/share/icons/hicolor/256x256/apps/otm.png \
#   ~/.local/share/mime/packages/otm.xml
set -eu
here=$(cd "$(dirname "$0")" && pwd)
data=${XDG_DATA_HOME:-$HOME/.local/share}
mkdir -p "$HOME/.local/opt" "$HOME/.local/bin" "$data/applications" \
    "$data/icons/hicolor/256x256/apps" "$data/mime/packages"
rm -rf "$HOME/.local/opt/otm"
cp -R "$here/otm" "$HOME/.local/opt/otm"
ln -sf "$HOME/.local/opt/otm/otm" "$HOME/.local/bin/otm"
sed "s|^Exec=otm|Exec=$HOME/.local/opt/otm/otm|" "$here/otm.desktop" > "$data/applications/otm.desktop"
cp "$here/otm.png" "$data/icons/hicolor/256x256/apps/otm.png"
cat > "$data/mime/packages/otm.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-otm-case">
    <comment>OTM case</comment>
    <icon name="otm"/>
    <glob pattern="*.otm"/>
  </mime-type>
</mime-info>
XML
command -v update-mime-database >/dev/null && update-mime-database "$data/mime" || true
command -v update-desktop-database >/dev/null && update-desktop-database "$data/applications" || true
command -v xdg-mime >/dev/null && xdg-mime default otm.desktop application/x-otm-case || true
echo "OTM installed: run 'otm' (make sure ~/.local/bin is on PATH) or use the menu entry."
