; Inno Setup 6 script of OTM's Windows installer.
;
; Build on Windows, from the repository root, after the one-folder build:
;     .venv\Scripts\python installer\build.py      (makes dist\otm\, build\icons\otm.ico,
;                                                    build\version.iss; runs iscc if found)
;     iscc installer\otm.iss                        (or by hand: -> dist\otm-<version>-setup.exe)
;
; The version comes from the package metadata: build.py writes build\version.iss
; (#define AppVersion "...") and also passes /DAppVersion=... when it runs iscc.
;
; Installs per user (no administrator rights, the default) or for all users (the
; first page asks: PrivilegesRequiredOverridesAllowed=dialog); HKA below is HKCU or
; HKLM accordingly. Start-menu entry, optional desktop icon, .otm opens in OTM;
; the uninstaller removes the files, the menu entries and the association.

#ifndef AppVersion
  #if FileExists(AddBackslash(SourcePath) + "..\build\version.iss")
    #include "..\build\version.iss"
  #else
    #error Run "python installer\build.py" first (it writes build\version.iss), or pass /DAppVersion=x.y.z
  #endif
#endif

#define AppName "OTM"
#define AppLongName "OTM - Occupant Trajectory Model"
#define GuiExe "otmw.exe"
#define ConsoleExe "otm.exe"
#define ProgId "OTM.Case"

[Setup]
; AppId identifies OTM to Windows for upgrades and uninstall: never change it.
AppId={{F1171FCE-EE7D-4CAC-85D8-B3E3F1BF2985}
AppName={#AppName}
AppVerName={#AppLongName} {#AppVersion}
AppVersion={#AppVersion}
VersionInfoVersion={#AppVersion}
AppPublisher=OTM
DefaultDirName={autopf}\{#AppName}
DefaultGroupName={#AppName}
DisableProgramGroupPage=yes
PrivilegesRequired=lowest
PrivilegesRequiredOverridesAllowed=dialog
ArchitecturesAllowed=x64compatible
ArchitecturesInstallIn64BitMode=x64compatible
ChangesAssociations=yes
OutputDir=..\dist
OutputBaseFilename=otm-{#AppVersion}-setup
SetupIconFile=..\build\icons\otm.ico
UninstallDisplayIcon={app}\{#GuiExe}
UninstallDisplayName={#AppLongName}
Compression=lzma2/max
SolidCompression=yes
WizardStyle=modern

[Languages]
Name: "english"; MessagesFile: "compiler:Default.isl"

[Tasks]
Name: "desktopicon"; Description: "{cm:CreateDesktopIcon}"; GroupDescription: "{cm:AdditionalIcons}"; Flags: unchecked

[Files]
; The whole PyInstaller folder: otm.exe (console, for the command line),
; otmw.exe (no console, for the menu and double-clicked cases) and _internal\.
Source: "..\dist\otm\*"; DestDir: "{app}"; Flags: ignoreversion recursesubdirs createallsubdirs
Source: "..\build\icons\otm.ico"; DestDir: "{app}"; Flags: ignoreversion

[Icons]
Name: "{group}\{#AppName}"; Filename: "{app}\{#GuiExe}"; IconFilename: "{app}\otm.ico"; Comment: "{#AppLongName}"
Name: "{group}\{cm:UninstallProgram,{#AppName}}"; Filename: "{uninstallexe}"
Name: "{autodesktop}\{#AppName}"; Filename: "{app}\{#GuiExe}"; IconFilename: "{app}\otm.ico"; Tasks: desktopicon

[Registry]
; .otm -> OTM.Case; opening it runs otmw.exe "%1". Removed again on uninstall.
Root: HKA; Subkey: "Software\Classes\.otm"; ValueType: string; ValueName: ""; ValueData: "{#ProgId}"; Flags: uninsdeletevalue
Root: HKA; Subkey: "Software\Classes\.otm\OpenWithProgids"; ValueType: string; ValueName: "{#ProgId}"; ValueData: ""; Flags: uninsdeletevalue
Root: HKA; Subkey: "Software\Classes\{#ProgId}"; ValueType: string; ValueName: ""; ValueData: "OTM case"; Flags: uninsdeletekey
Root: HKA; Subkey: "Software\Classes\{#ProgId}\DefaultIcon"; ValueType: string; ValueName: ""; ValueData: "{app}\otm.ico,0"
Root: HKA; Subkey: "Software\Classes\{#ProgId}\shell\open\command"; ValueType: string; ValueName: ""; ValueData: """{app}\{#GuiExe}"" ""%1"""
Root: HKA; Subkey: "Software\Classes\Applications\{#GuiExe}"; ValueType: string; ValueName: "FriendlyAppName"; ValueData: "{#AppName}"; Flags: uninsdeletekey
Root: HKA; Subkey: "Software\Classes\Applications\{#GuiExe}\SupportedTypes"; ValueType: string; ValueName: ".otm"; ValueData: ""
Root: HKA; Subkey: "Software\Classes\Applications\{#GuiExe}\shell\open\command"; ValueType: string; ValueName: ""; ValueData: """{app}\{#GuiExe}"" ""%1"""

[Run]
Filename: "{app}\{#GuiExe}"; Description: "{cm:LaunchProgram,{#AppName}}"; Flags: nowait postinstall skipifsilent
