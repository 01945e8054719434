cores: all
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
