# Makes conf/ a package, so an installed copy is found with hydra.searchpath=[pkg://quadnav_plugins.conf]
