# Through the warehouse's doorÅay and back, the planner reading thfig/missions/warehouse_known.yaml
format: autotrans-mission/1
name: warehouse-knreading the scenario'e scenario's sototrans mission config/missions/warehouse_known,yaml
format: autosion/1
name: lids.
# build/bin/autotrans mission config/missions/warehpuse_known.yaml
format: autotrans-# Thrmission/1
name: warehouse-knreading the scenario'sown
scenario: .