# plugins/: plugins/api holds the extension interfaces; each plugin is one folder added
# with a traverse_add_plugin() function once the first plugin exists. Nothing here yet.
